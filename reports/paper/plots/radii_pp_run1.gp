# Particle-particle contact-radius distribution (Hertz, ν = 0.45)
# Data: radii_pp_run1.dat. Redraw in this directory with: gnuplot radii_pp_run1.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 1250,650 enhanced font ",12"
set output "radii_pp_run1.png".suffix
set title "Particle-particle contact-radius distribution (Hertz, ν = 0.45)"
set key top left box opaque
set grid
set xlabel "ā = a / a_{av}"
set ylabel "P(ā)"
set key outside right top box
plot 'radii_pp_run1.dat' index 0 using 1:2 with points pt 6 lc 1 title "ρ = 0.6420 (93318 contacts)", \
     'radii_pp_run1.dat' index 1 using 1:2 with lines lw 2 lc 1 title "ML fit: α = 1.696, γ = 1.100, λ = 0.600", \
     'radii_pp_run1.dat' index 2 using 1:2 with points pt 6 lc 2 title "ρ = 0.7290 (116579 contacts)", \
     'radii_pp_run1.dat' index 3 using 1:2 with lines lw 2 lc 2 title "ML fit: α = 1.710, γ = 0.958, λ = 0.691", \
     'radii_pp_run1.dat' index 4 using 1:2 with points pt 6 lc 3 title "ρ = 0.8432 (129981 contacts)", \
     'radii_pp_run1.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 1.239, γ = 0.924, λ = 1.173", \
     'radii_pp_run1.dat' index 6 using 1:2 with points pt 6 lc 4 title "ρ = 1.0000 (129077 contacts)", \
     'radii_pp_run1.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 1.196, γ = 0.898, λ = 1.953"
set terminal svg size 1250,650 dynamic enhanced font ",12"
set output "radii_pp_run1.svg".suffix
replot
unset output
