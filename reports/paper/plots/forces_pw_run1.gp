# Particle-wall contact-force distribution (Hertz, ν = 0.45)
# Data: forces_pw_run1.dat. Redraw in this directory with: gnuplot forces_pw_run1.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 900,650 enhanced font ",12"
set output "forces_pw_run1.png".suffix
set title "Particle-wall contact-force distribution (Hertz, ν = 0.45)"
set key top left box opaque
set grid
set xlabel "f̄ = f / f_{av}"
set ylabel "P(f̄)"
set logscale y
set yrange [1e-4:30]
set format y "10^{%L}"
set key top right
plot 'forces_pw_run1.dat' index 0 using 1:2 with points pt 4 lc 1 title "ρ = 0.6420 (5392 contacts)", \
     'forces_pw_run1.dat' index 1 using 1:2 with lines lw 2 lc 1 title "ML fit: α = 1.543, γ = 1.000, λ = 0.818", \
     'forces_pw_run1.dat' index 2 using 1:2 with points pt 4 lc 2 title "ρ = 0.7290 (5908 contacts)", \
     'forces_pw_run1.dat' index 3 using 1:2 with lines lw 2 lc 2 title "ML fit: α = 1.937, γ = 1.000, λ = 1.381", \
     'forces_pw_run1.dat' index 4 using 1:2 with points pt 4 lc 3 title "ρ = 0.8432 (6161 contacts)", \
     'forces_pw_run1.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 1.978, γ = 1.000, λ = 1.924", \
     'forces_pw_run1.dat' index 6 using 1:2 with points pt 4 lc 4 title "ρ = 1.0000 (6456 contacts)", \
     'forces_pw_run1.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 1.994, γ = 1.000, λ = 2.793", \
     'forces_pw_run1.dat' index 8 using 1:2 with lines lw 2 dt 3 lc rgb "black" title "Mueth et al. 1998: 3.0 (1 - 0.75 e^{-f^2}) e^{-1.5 f}"
set terminal svg size 900,650 dynamic enhanced font ",12"
set output "forces_pw_run1.svg".suffix
replot
unset output
