set terminal pngcairo size 800,560
set output 'beta_H_punch.png'
set xlabel 'D / 2R (die diameter in particle diameters)'
set ylabel 'beta_H (punch)'
set key outside bottom center
set xrange [0:46]
set offsets 0, 0, graph 0.05, graph 0.05
plot 'beta_H_punch.dat' index 0 using 1:2:3:4 with yerrorlines title 'hertz nu 0.35', \
     '+' using (40):(1.491):(0.002982) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.35', \
     1.491 with lines dashtype 2 notitle, \
     'beta_H_punch.dat' index 1 using 1:2:3:4 with yerrorlines title 'hertz nu 0.45', \
     '+' using (40):(1.498):(0.001498) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.45', \
     1.498 with lines dashtype 2 notitle
