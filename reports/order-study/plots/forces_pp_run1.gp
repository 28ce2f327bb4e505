# Particle-particle contact-force distribution (Hertz, ν = 0.35)
# Data: forces_pp_run1.dat. Redraw in this directory with: gnuplot forces_pp_run1.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 900,650 enhanced font ",12"
set output "forces_pp_run1.png".suffix
set title "Particle-particle contact-force distribution (Hertz, ν = 0.35)"
set key top left box opaque
set grid
set xlabel "f̄ = f / f_{av}"
set ylabel "P(f̄)"
set logscale y
set yrange [1e-4:30]
set format y "10^{%L}"
set key top right
plot 'forces_pp_run1.dat' index 0 using 1:2 with points pt 6 lc 1 title "ρ = 0.6064 (4766 contacts)", \
     'forces_pp_run1.dat' index 1 using 1:2 with lines lw 2 lc 1 title "ML fit: α = 1.674, γ = 0.873, λ = 0.794", \
     'forces_pp_run1.dat' index 2 using 1:2 with points pt 6 lc 2 title "ρ = 0.6979 (6275 contacts)", \
     'forces_pp_run1.dat' index 3 using 1:2 with lines lw 2 lc 2 title "ML fit: α = 1.848, γ = 0.800, λ = 0.859", \
     'forces_pp_run1.dat' index 4 using 1:2 with points pt 6 lc 3 title "ρ = 0.8221 (6172 contacts)", \
     'forces_pp_run1.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 1.924, γ = 0.791, λ = 0.887", \
     'forces_pp_run1.dat' index 6 using 1:2 with points pt 6 lc 4 title "ρ = 1.0000 (5360 contacts)", \
     'forces_pp_run1.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 2.181, γ = 0.718, λ = 0.977"
set terminal svg size 900,650 dynamic enhanced font ",12"
set output "forces_pp_run1.svg".suffix
replot
unset output
