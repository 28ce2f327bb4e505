# Sensitivity of Z̄ to ε_{tol} (Gap fixed) (Hertz, ν = 0.35)
# Data: sensitivity_eps_run1.dat. Redraw in this directory with: gnuplot sensitivity_eps_run1.gp
if (!exists("suffix")) suffix = ""
set encoding utf8
set terminal pngcairo size 900,650 enhanced font ",12"
set output "sensitivity_eps_run1.png".suffix
set title "Sensitivity of Z̄ to ε_{tol} (Gap fixed) (Hertz, ν = 0.35)"
set key top left box opaque
set grid
set xlabel "relative density ρ"
set ylabel "Z̄"
plot 'sensitivity_eps_run1.dat' index 0 using 1:2 with linespoints pt 4 lc 1 title "ε_{tol} = 0.1 %", \
     'sensitivity_eps_run1.dat' index 1 using 1:2 with linespoints pt 5 lc 2 title "ε_{tol} = 0.05 %", \
     'sensitivity_eps_run1.dat' index 2 using 1:2 with linespoints pt 6 lc 3 title "ε_{tol} = 0.01 %", \
     'sensitivity_eps_run1.dat' index 3 using 1:2 with linespoints pt 7 lc 4 title "ε_{tol} = 0.005 %"
set terminal svg size 900,650 dynamic enhanced font ",12"
set output "sensitivity_eps_run1.svg".suffix
replot
unset output
