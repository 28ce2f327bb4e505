# Particle-wall contact-radius distribution (Hertz, ν = 0.35)
# Data: radii_pw_run1.dat. Redraw in this directory with: gnuplot radii_pw_run1.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 1250,650 enhanced font ",12"
set output "radii_pw_run1.png".suffix
set title "Particle-wall contact-radius distribution (Hertz, ν = 0.35)"
set key top left box opaque
set grid
set xlabel "ā = a / a_{av}"
set ylabel "P(ā)"
set key outside right top box
plot 'radii_pw_run1.dat' index 0 using 1:2 with points pt 4 lc 1 title "ρ = 0.6064 (959 contacts)", \
     'radii_pw_run1.dat' index 2 using 1:2 with points pt 4 lc 2 title "ρ = 0.6979 (1221 contacts)", \
     'radii_pw_run1.dat' index 4 using 1:2 with points pt 4 lc 3 title "ρ = 0.8221 (1299 contacts)", \
     'radii_pw_run1.dat' index 5 using 1:2 with lines lw 2 lc 3 title "ML fit: α = 1.817, γ = 1.457, λ = 1.165", \
     'radii_pw_run1.dat' index 6 using 1:2 with points pt 4 lc 4 title "ρ = 1.0000 (1365 contacts)", \
     'radii_pw_run1.dat' index 7 using 1:2 with lines lw 2 lc 4 title "ML fit: α = 1.752, γ = 1.645, λ = 1.654"
set terminal svg size 1250,650 dynamic enhanced font ",12"
set output "radii_pw_run1.svg".suffix
replot
unset output
