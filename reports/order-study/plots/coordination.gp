# Mechanical coordination number against relative density
# Data: coordination.dat. Redraw in this directory with: gnuplot coordination.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 1350,650 enhanced font ",12"
set output "coordination.png".suffix
set title "Mechanical coordination number against relative density"
set key top left box opaque
set grid
set xlabel "relative density ρ"
set ylabel "Z̄ (bulk, rattlers included)"
set key outside right top box
plot 'coordination.dat' index 0 using 1:2 with points pt 7 lc 1 title "Hertz, ν = 0.35 [monodisperse] (jammed, fitted)", \
     'coordination.dat' index 1 using 1:2 with points pt 6 lc 1 title "Hertz, ν = 0.35 [monodisperse] (not jammed)", \
     'coordination.dat' index 3 using 1:2 with lines lw 2 lc 1 title "fit: ρ_c = 0.6071, Z̄_c = 3.302, θ = 0.295", \
     'coordination.dat' index 4 using 1:2 with points pt 7 lc 2 title "Hertz, ν = 0.35 [polydisperse] (jammed, fitted)", \
     'coordination.dat' index 5 using 1:2 with points pt 6 lc 2 title "Hertz, ν = 0.35 [polydisperse] (not jammed)", \
     'coordination.dat' index 7 using 1:2 with lines lw 2 lc 2 title "fit: ρ_c = 0.6000, Z̄_c = 4.818, θ = 0.429"
set terminal svg size 1350,650 dynamic enhanced font ",12"
set output "coordination.svg".suffix
replot
unset output
