set terminal pngcairo size 800,560
set output 'K_H_punch.png'
set xlabel 'D / 2R (die diameter in particle diameters)'
set ylabel 'K_H (punch) (MPa)'
set key outside bottom center
set xrange [0:46]
set offsets 0, 0, graph 0.05, graph 0.05
plot 'K_H_punch.dat' index 0 using 1:2:3:4 with yerrorlines title 'hertz nu 0.35', \
     '+' using (40):(1301):(3.903) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.35', \
     1301 with lines dashtype 2 notitle, \
     'K_H_punch.dat' index 1 using 1:2:3:4 with yerrorlines title 'hertz nu 0.45', \
     '+' using (40):(1454):(2.908) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.45', \
     1454 with lines dashtype 2 notitle
