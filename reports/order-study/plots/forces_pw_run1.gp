# Particle-wall contact-force distribution (Hertz, ν = 0.35)
# Data: forces_pw_run1.dat. Redraw in this directory with: gnuplot forces_pw_run1.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 900,650 enhanced font ",12"
set output "forces_pw_run1.png".suffix
set title "Particle-wall contact-force distribution (Hertz, ν = 0.35)"
set key top left box opaque
set grid
set xlabel "f̄ = f / f_{av}"
set ylabel "P(f̄)"
set logscale y
set yrange [1e-4:30]
set format y "10^{%L}"
set key top right
plot 'forces_pw_run1.dat' index 0 using 1:2 with points pt 4 lc 1 title "ρ = 0.6064 (959 contacts)", \
     'forces_pw_run1.dat' index 1 using 1:2 with lines lw 2 lc 1 title "ML fit: α = 1.419, γ = 1.000, λ = 0.822", \
     'forces_pw_run1.dat' index 2 using 1:2 with points pt 4 lc 2 title "ρ = 0.6979 (1221 contacts)", \
     'forces_pw_run1.dat' index 3 using 1:2 with lines lw 2 lc 2 title "ML fit: α = 1.766, γ = 1.000, λ = 0.966", \
     'forces_pw_run1.dat' index 4 using 1:2 with points pt 4 lc 3 title "ρ = 0.8221 (1299 contacts)", \
     'forces_pw_run1.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 1.967, γ = 1.000, λ = 1.430", \
     'forces_pw_run1.dat' index 6 using 1:2 with points pt 4 lc 4 title "ρ = 1.0000 (1365 contacts)", \
     'forces_pw_run1.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 1.996, γ = 1.000, λ = 1.907", \
     'forces_pw_run1.dat' index 8 using 1:2 with lines lw 2 dt 3 lc rgb "black" title "Mueth et al. 1998: 3.0 (1 - 0.75 e^{-f^2}) e^{-1.5 f}"
set terminal svg size 900,650 dynamic enhanced font ",12"
set output "forces_pw_run1.svg".suffix
replot
unset output
