# Local coordination number and its binomial model (Hertz, ν = 0.35)
# Data: binomial_run0.dat. Redraw in this directory with: gnuplot binomial_run0.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 900,650 enhanced font ",12"
set output "binomial_run0.png".suffix
set title "Local coordination number and its binomial model (Hertz, ν = 0.35)"
set key top left box opaque
set grid
set xlabel "Z"
set ylabel "fraction of bulk particles"
set style fill transparent solid 0.35 noborder
set boxwidth 0.4
plot 'binomial_run0.dat' index 0 using ($1 + -0.2):2 with boxes lc 1 title "ρ = 0.6071, Z̄ = 3.035", \
     'binomial_run0.dat' index 1 using ($1 + 0.2):2 with boxes lc 2 title "ρ = 1.0000, Z̄ = 11.476", \
     'binomial_run0.dat' index 1 using 1:3 with linespoints pt 7 lw 2 lc 2 title "B(13, 0.9560)"
set terminal svg size 900,650 dynamic enhanced font ",12"
set output "binomial_run0.svg".suffix
replot
unset output
