# Particle-wall contact-radius distribution (Hertz, ν = 0.35)
# Data: radii_pw_run0.dat. Redraw in this directory with: gnuplot radii_pw_run0.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 1250,650 enhanced font ",12"
set output "radii_pw_run0.png".suffix
set title "Particle-wall contact-radius distribution (Hertz, ν = 0.35)"
set key top left box opaque
set grid
set xlabel "ā = a / a_{av}"
set ylabel "P(ā)"
set key outside right top box
plot 'radii_pw_run0.dat' index 0 using 1:2 with points pt 4 lc 1 title "ρ = 0.6071 (204 contacts)", \
     'radii_pw_run0.dat' index 2 using 1:2 with points pt 4 lc 2 title "ρ = 0.6931 (1238 contacts)", \
     'radii_pw_run0.dat' index 4 using 1:2 with points pt 4 lc 3 title "ρ = 0.8187 (1317 contacts)", \
     'radii_pw_run0.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 1.180, γ = 1.301, λ = 2.162", \
     'radii_pw_run0.dat' index 6 using 1:2 with points pt 4 lc 4 title "ρ = 1.0000 (1377 contacts)", \
     'radii_pw_run0.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 2.810, γ = 3.198, λ = 1.361"
set terminal svg size 1250,650 dynamic enhanced font ",12"
set output "radii_pw_run0.svg".suffix
replot
unset output
