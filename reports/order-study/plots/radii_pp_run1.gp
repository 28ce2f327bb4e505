# Particle-particle contact-radius distribution (Hertz, ν = 0.35)
# Data: radii_pp_run1.dat. Redraw in this directory with: gnuplot radii_pp_run1.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 1250,650 enhanced font ",12"
set output "radii_pp_run1.png".suffix
set title "Particle-particle contact-radius distribution (Hertz, ν = 0.35)"
set key top left box opaque
set grid
set xlabel "ā = a / a_{av}"
set ylabel "P(ā)"
set key outside right top box
plot 'radii_pp_run1.dat' index 0 using 1:2 with points pt 6 lc 1 title "ρ = 0.6064 (4766 contacts)", \
     'radii_pp_run1.dat' index 1 using 1:2 with lines lw 2 lc 1 title "ML fit: α = 1.121, γ = 1.687, λ = 1.179", \
     'radii_pp_run1.dat' index 2 using 1:2 with points pt 6 lc 2 title "ρ = 0.6979 (6275 contacts)", \
     'radii_pp_run1.dat' index 3 using 1:2 with lines lw 2 lc 2 title "ML fit: α = 1.762, γ = 0.926, λ = 0.696", \
     'radii_pp_run1.dat' index 4 using 1:2 with points pt 6 lc 3 title "ρ = 0.8221 (6172 contacts)", \
     'radii_pp_run1.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 1.764, γ = 0.904, λ = 0.744", \
     'radii_pp_run1.dat' index 6 using 1:2 with points pt 6 lc 4 title "ρ = 1.0000 (5360 contacts)", \
     'radii_pp_run1.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 2.050, γ = 0.891, λ = 0.805"
set terminal svg size 1250,650 dynamic enhanced font ",12"
set output "radii_pp_run1.svg".suffix
replot
unset output
