# Particle-wall contact-radius distribution (Hertz, ν = 0.45)
# Data: radii_pw_run1.dat. Redraw in this directory with: gnuplot radii_pw_run1.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 1250,650 enhanced font ",12"
set output "radii_pw_run1.png".suffix
set title "Particle-wall contact-radius distribution (Hertz, ν = 0.45)"
set key top left box opaque
set grid
set xlabel "ā = a / a_{av}"
set ylabel "P(ā)"
set key outside right top box
plot 'radii_pw_run1.dat' index 0 using 1:2 with points pt 4 lc 1 title "ρ = 0.6420 (5392 contacts)", \
     'radii_pw_run1.dat' index 1 using 1:2 with lines lw 2 lc 1 title "ML fit: α = 1.587, γ = 0.781, λ = 0.655", \
     'radii_pw_run1.dat' index 2 using 1:2 with points pt 4 lc 2 title "ρ = 0.7290 (5908 contacts)", \
     'radii_pw_run1.dat' index 3 using 1:2 with lines lw 2 lc 2 title "ML fit: α = 1.227, γ = 1.230, λ = 1.760", \
     'radii_pw_run1.dat' index 4 using 1:2 with points pt 4 lc 3 title "ρ = 0.8432 (6161 contacts)", \
     'radii_pw_run1.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 0.953, γ = 1.296, λ = 3.738", \
     'radii_pw_run1.dat' index 6 using 1:2 with points pt 4 lc 4 title "ρ = 1.0000 (6456 contacts)", \
     'radii_pw_run1.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 1.138, γ = 0.932, λ = 4.478"
set terminal svg size 1250,650 dynamic enhanced font ",12"
set output "radii_pw_run1.svg".suffix
replot
unset output
