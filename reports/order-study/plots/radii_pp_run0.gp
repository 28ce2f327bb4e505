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
plot 'radii_pp_run0.dat' index 0 using 1:2 with points pt 6 lc 1 title "ρ = 0.6071 (2480 contacts)", \
     'radii_pp_run0.dat' index 2 using 1:2 with points pt 6 lc 2 title "ρ = 0.6931 (6394 contacts)", \
     'radii_pp_run0.dat' index 3 using 1:2 with lines lw 2 lc 2 title "ML fit: α = 1.739, γ = 0.918, λ = 0.671", \
     'radii_pp_run0.dat' index 4 using 1:2 with points pt 6 lc 3 title "ρ = 0.8187 (6119 contacts)", \
     'radii_pp_run0.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 1.658, γ = 0.899, λ = 0.859", \
     'radii_pp_run0.dat' index 6 using 1:2 with points pt 6 lc 4 title "ρ = 1.0000 (5114 contacts)", \
     'radii_pp_run0.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 1.346, γ = 0.814, λ = 1.640"
set terminal svg size 1250,650 dynamic enhanced font ",12"
set output "radii_pp_run0.svg".suffix
replot
unset output
