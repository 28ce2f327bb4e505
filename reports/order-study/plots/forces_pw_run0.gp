# Particle-wall contact-force distribution (Hertz, ν = 0.35)
# Data: forces_pw_run0.dat. Redraw in this directory with: gnuplot forces_pw_run0.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 900,650 enhanced font ",12"
set output "forces_pw_run0.png".suffix
set title "Particle-wall contact-force distribution (Hertz, ν = 0.35)"
set key top left box opaque
set grid
set xlabel "f̄ = f / f_{av}"
set ylabel "P(f̄)"
set logscale y
set yrange [1e-4:30]
set format y "10^{%L}"
set key top right
plot 'forces_pw_run0.dat' index 0 using 1:2 with points pt 4 lc 1 title "ρ = 0.6071 (204 contacts)", \
     'forces_pw_run0.dat' index 1 using 1:2 with lines lw 2 lc 1 title "ML fit: α = 1.989, γ = 1.000, λ = 2.383", \
     'forces_pw_run0.dat' index 2 using 1:2 with points pt 4 lc 2 title "ρ = 0.6931 (1238 contacts)", \
     'forces_pw_run0.dat' index 3 using 1:2 with lines lw 2 lc 2 title "ML fit: α = 1.868, γ = 1.000, λ = 1.097", \
     'forces_pw_run0.dat' index 4 using 1:2 with points pt 4 lc 3 title "ρ = 0.8187 (1317 contacts)", \
     'forces_pw_run0.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 1.969, γ = 1.000, λ = 1.602", \
     'forces_pw_run0.dat' index 6 using 1:2 with points pt 4 lc 4 title "ρ = 1.0000 (1377 contacts)", \
     'forces_pw_run0.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 1.997, γ = 1.000, λ = 2.318", \
     'forces_pw_run0.dat' index 8 using 1:2 with lines lw 2 dt 3 lc rgb "black" title "Mueth et al. 1998: 3.0 (1 - 0.75 e^{-f^2}) e^{-1.5 f}"
set terminal svg size 900,650 dynamic enhanced font ",12"
set output "forces_pw_run0.svg".suffix
replot
unset output
