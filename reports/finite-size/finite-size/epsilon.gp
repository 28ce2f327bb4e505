set terminal pngcairo size 800,560
set output 'epsilon.png'
set xlabel 'D / 2R (die diameter in particle diameters)'
set ylabel 'epsilon'
set key outside bottom center
set xrange [0:46]
set offsets 0, 0, graph 0.05, graph 0.05
plot 'epsilon.dat' index 0 using 1:2:3:4 with yerrorlines title 'hertz nu 0.35', \
     '+' using (40):(1.723):(0.020676) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.35', \
     1.723 with lines dashtype 2 notitle, \
     'epsilon.dat' index 1 using 1:2:3:4 with yerrorlines title 'hertz nu 0.45', \
     '+' using (40):(1.795):(0.02872) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.45', \
     1.795 with lines dashtype 2 notitle
