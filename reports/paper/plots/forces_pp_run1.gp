# Particle-particle contact-force distribution (Hertz, ν = 0.45)
# Data: forces_pp_run1.dat. Redraw in this directory with: gnuplot forces_pp_run1.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 900,650 enhanced font ",12"
set output "forces_pp_run1.png".suffix
set title "Particle-particle contact-force distribution (Hertz, ν = 0.45)"
set key top left box opaque
set grid
set xlabel "f̄ = f / f_{av}"
set ylabel "P(f̄)"
set logscale y
set yrange [1e-4:30]
set format y "10^{%L}"
set key top right
plot 'forces_pp_run1.dat' index 0 using 1:2 with points pt 6 lc 1 title "ρ = 0.6420 (93318 contacts)", \
     'forces_pp_run1.dat' index 1 using 1:2 with lines lw 2 lc 1 title "ML fit: α = 1.686, γ = 0.821, λ = 0.798", \
     'forces_pp_run1.dat' index 2 using 1:2 with points pt 6 lc 2 title "ρ = 0.7290 (116579 contacts)", \
     'forces_pp_run1.dat' index 3 using 1:2 with lines lw 2 lc 2 title "ML fit: α = 1.789, γ = 0.807, λ = 0.837", \
     'forces_pp_run1.dat' index 4 using 1:2 with points pt 6 lc 3 title "ρ = 0.8432 (129981 contacts)", \
     'forces_pp_run1.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 1.913, γ = 0.847, λ = 0.883", \
     'forces_pp_run1.dat' index 6 using 1:2 with points pt 6 lc 4 title "ρ = 1.0000 (129077 contacts)", \
     'forces_pp_run1.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 2.756, γ = 0.376, λ = 1.160"
set terminal svg size 900,650 dynamic enhanced font ",12"
set output "forces_pp_run1.svg".suffix
replot
unset output
