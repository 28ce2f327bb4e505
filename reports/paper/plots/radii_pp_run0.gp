# Particle-particle contact-radius distribution (Hertz, ν = 0.35)
# Data: radii_pp_run0.dat. Redraw in this directory with: gnuplot radii_pp_run0.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 1250,650 enhanced font ",12"
set output "radii_pp_run0.png".suffix
set title "Particle-particle contact-radius distribution (Hertz, ν = 0.35)"
set key top left box opaque
set grid
set xlabel "ā = a / a_{av}"
set ylabel "P(ā)"
set key outside right top box
plot 'radii_pp_run0.dat' index 0 using 1:2 with points pt 6 lc 1 title "ρ = 0.6420 (93399 contacts)", \
     'radii_pp_run0.dat' index 1 using 1:2 with lines lw 2 lc 1 title "ML fit: α = 1.671, γ = 1.006, λ = 0.633", \
     'radii_pp_run0.dat' index 2 using 1:2 with points pt 6 lc 2 title "ρ = 0.7290 (115951 contacts)", \
     'radii_pp_run0.dat' index 3 using 1:2 with lines lw 2 lc 2 title "ML fit: α = 1.685, γ = 0.916, λ = 0.718", \
     'radii_pp_run0.dat' index 4 using 1:2 with points pt 6 lc 3 title "ρ = 0.8432 (128886 contacts)", \
     'radii_pp_run0.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 1.324, γ = 0.899, λ = 1.077", \
     'radii_pp_run0.dat' index 6 using 1:2 with points pt 6 lc 4 title "ρ = 1.0000 (128346 contacts)", \
     'radii_pp_run0.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 1.277, γ = 0.886, λ = 1.668"
set terminal svg size 1250,650 dynamic enhanced font ",12"
set output "radii_pp_run0.svg".suffix
replot
unset output
