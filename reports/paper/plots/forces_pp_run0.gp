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
plot 'forces_pp_run0.dat' index 0 using 1:2 with points pt 6 lc 1 title "ρ = 0.6420 (93399 contacts)", \
     'forces_pp_run0.dat' index 1 using 1:2 with lines lw 2 lc 1 title "ML fit: α = 1.695, γ = 0.808, λ = 0.802", \
     'forces_pp_run0.dat' index 2 using 1:2 with points pt 6 lc 2 title "ρ = 0.7290 (115951 contacts)", \
     'forces_pp_run0.dat' index 3 using 1:2 with lines lw 2 lc 2 title "ML fit: α = 1.807, γ = 0.809, λ = 0.844", \
     'forces_pp_run0.dat' index 4 using 1:2 with points pt 6 lc 3 title "ρ = 0.8432 (128886 contacts)", \
     'forces_pp_run0.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 1.931, γ = 0.839, λ = 0.890", \
     'forces_pp_run0.dat' index 6 using 1:2 with points pt 6 lc 4 title "ρ = 1.0000 (128346 contacts)", \
     'forces_pp_run0.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 2.662, γ = 0.458, λ = 1.131"
set terminal svg size 900,650 dynamic enhanced font ",12"
set output "forces_pp_run0.svg".suffix
replot
unset output
