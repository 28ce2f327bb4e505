# Mean number of closest neighbours N̄ = Z̄/p against Z̄ (jammed frames)
# Data: neighbours.dat. Redraw in this directory with: gnuplot neighbours.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 1200,650 enhanced font ",12"
set output "neighbours.png".suffix
set title "Mean number of closest neighbours N̄ = Z̄/p against Z̄ (jammed frames)"
set key top left box opaque
set grid
set xlabel "Z̄"
set ylabel "N̄"
set key outside right top box
plot 'neighbours.dat' index 0 using 1:2 with points pt 7 lc 1 title "Hertz, ν = 0.35 [monodisperse]", \
     'neighbours.dat' index 1 using 1:2 with lines lw 2 lc 1 title "fit: N̄_c = 6.099, ε = 0.862", \
     'neighbours.dat' index 2 using 1:2 with points pt 7 lc 2 title "Hertz, ν = 0.35 [polydisperse]", \
     'neighbours.dat' index 3 using 1:2 with lines lw 2 lc 2 title "fit: N̄_c = 9.331, ε = 2.065"
set terminal svg size 1200,650 dynamic enhanced font ",12"
set output "neighbours.svg".suffix
replot
unset output
