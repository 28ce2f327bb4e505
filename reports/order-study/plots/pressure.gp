# Punch (solid) and die-wall (dashed) pressure against relative density
# Data: pressure.dat. Redraw in this directory with: gnuplot pressure.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 1750,650 enhanced font ",12"
set output "pressure.png".suffix
set title "Punch (solid) and die-wall (dashed) pressure against relative density"
set key top left box opaque
set grid
set xlabel "relative density ρ"
set ylabel "pressure (MPa)"
set key outside right top box
plot 'pressure.dat' index 0 using 1:2 with points pt 7 lc 1 title "punch, Hertz, ν = 0.35 [monodisperse]", \
     'pressure.dat' index 1 using 1:2 with points pt 6 lc 1 title "wall, Hertz, ν = 0.35 [monodisperse]", \
     'pressure.dat' index 2 using 1:2 with lines lw 2 dt 1 lc 1 title "fit: K_H = 1683 MPa, β_H = 1.766", \
     'pressure.dat' index 3 using 1:2 with lines lw 2 dt 2 lc 1 title "fit: K_H = 1468 MPa, β_H = 1.768", \
     'pressure.dat' index 4 using 1:2 with points pt 7 lc 2 title "punch, Hertz, ν = 0.35 [polydisperse]", \
     'pressure.dat' index 5 using 1:2 with points pt 6 lc 2 title "wall, Hertz, ν = 0.35 [polydisperse]", \
     'pressure.dat' index 6 using 1:2 with lines lw 2 dt 1 lc 2 title "fit: K_H = 1558 MPa, β_H = 1.731", \
     'pressure.dat' index 7 using 1:2 with lines lw 2 dt 2 lc 2 title "fit: K_H = 1426 MPa, β_H = 1.753"
set terminal svg size 1750,650 dynamic enhanced font ",12"
set output "pressure.svg".suffix
replot
unset output
