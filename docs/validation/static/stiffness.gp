set terminal pngcairo size 800,600
set output 'stiffness.png'
set datafile separator ','
set key off
set grid
set xlabel 'deflection [mm]'
set ylabel 'vertical load [N]'
set title 'Load-deflection, flat road'
plot 'stiffness.csv' every ::1 using ($1*1000):2 with linespoints lw 2
