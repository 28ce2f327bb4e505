# Crystal-like particles (q6, 12 neighbours) against relative density
# Data: structure.dat. Redraw in this directory with: gnuplot structure.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 1300,650 enhanced font ",12"
set output "structure.png".suffix
set title "Crystal-like particles (q6, 12 neighbours) against relative density"
set key top left box opaque
set grid
set xlabel "relative density ρ"
set ylabel "crystal-like fraction"
set yrange [0:1]
set key outside right top box
plot 'structure.dat' index 0 using 1:2 with linespoints pt 7 lc 1 title "Hertz, ν = 0.35 (bulk)", \
     'structure.dat' index 0 using 1:3 with linespoints pt 6 dt 2 lc 1 title "Hertz, ν = 0.35 (within Gap of a wall)", \
     'structure.dat' index 1 using 1:2 with linespoints pt 7 lc 2 title "Hertz, ν = 0.45 (bulk)", \
     'structure.dat' index 1 using 1:3 with linespoints pt 6 dt 2 lc 2 title "Hertz, ν = 0.45 (within Gap of a wall)"
set terminal svg size 1300,650 dynamic enhanced font ",12"
set output "structure.svg".suffix
replot
unset output
