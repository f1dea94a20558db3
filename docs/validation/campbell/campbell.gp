set terminal pngcairo size 900,650
set output 'campbell.png'
set datafile separator ','
set grid
set xlabel 'speed [m/s]'
set ylabel 'frequency [Hz]'
set key outside right
set title 'Campbell diagram (free rolling, linear model)'
plot 'campbell_tracked.csv' every ::1 using 1:2 w lp pt 7 lw 2 t 'fore-aft', \
     '' every ::1 using 1:3 w lp pt 5 lw 2 t 'vertical', \
     'campbell.csv' every ::1 using 1:2 w p pt 1 lc 'gray' t 'all modes'
