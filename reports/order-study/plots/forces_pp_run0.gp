# Particle-particle contact-force distribution (Hertz, ν = 0.35)
# Data: forces_pp_run0.dat. Redraw in this directory with: gnuplot forces_pp_run0.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 900,650 enhanced font ",12"
set output "forces_pp_run0.png".suffix
set title "Particle-particle contact-force distribution (Hertz, ν = 0.35)"
set key top left box opaque
set grid
set xlabel "f̄ = f / f_{av}"
set ylabel "P(f̄)"
set logscale y
set yrange [1e-4:30]
set format y "10^{%L}"
set key top right
plot 'forces_pp_run0.dat' index 0 using 1:2 with points pt 6 lc 1 title "ρ = 0.6071 (2480 contacts)", \
     'forces_pp_run0.dat' index 1 using 1:2 with lines lw 2 lc 1 title "ML fit: α = 2.922, γ = 0.238, λ = 1.209", \
     'forces_pp_run0.dat' index 2 using 1:2 with points pt 6 lc 2 title "ρ = 0.6931 (6394 contacts)", \
     'forces_pp_run0.dat' index 3 using 1:2 with lines lw 2 lc 2 title "ML fit: α = 1.773, γ = 0.803, λ = 0.831", \
     'forces_pp_run0.dat' index 4 using 1:2 with points pt 6 lc 3 title "ρ = 0.8187 (6119 contacts)", \
     'forces_pp_run0.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 1.987, γ = 0.793, λ = 0.909", \
     'forces_pp_run0.dat' index 6 using 1:2 with points pt 6 lc 4 title "ρ = 1.0000 (5114 contacts)", \
     'forces_pp_run0.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 2.678, γ = 0.441, λ = 1.136"
set terminal svg size 900,650 dynamic enhanced font ",12"
set output "forces_pp_run0.svg".suffix
replot
unset output
