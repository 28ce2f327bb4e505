# Force-distribution parameters against relative density (Hertz, ν = 0.35)
# Data: force_parameters_run0.dat. Redraw in this directory with: gnuplot force_parameters_run0.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 1150,650 enhanced font ",12"
set output "force_parameters_run0.png".suffix
set title "Force-distribution parameters against relative density (Hertz, ν = 0.35)"
set key top left box opaque
set grid
set xlabel "relative density ρ"
set ylabel "parameter"
set key outside right top box
plot 'force_parameters_run0.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc 1 title "α_{PP}", \
     'force_parameters_run0.dat' index 1 using 1:2:3:4 with yerrorbars pt 5 lc 2 title "γ_{PP}", \
     'force_parameters_run0.dat' index 2 using 1:2:3:4 with yerrorbars pt 6 lc 3 title "α_{PW}", \
     'force_parameters_run0.dat' index 3 using 1:2:3:4 with yerrorbars pt 4 lc 4 title "λ_{PW}", \
     'force_parameters_run0.dat' index 4 using 1:2 with lines lw 2 lc 1 title "α_{PP} - 1 = 0.885 (ρ - ρ_c)^{-0.030}"
set terminal svg size 1150,650 dynamic enhanced font ",12"
set output "force_parameters_run0.svg".suffix
replot
unset output
