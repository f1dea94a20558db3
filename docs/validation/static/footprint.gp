set terminal pngcairo size 800,600
set output 'footprint.png'
set datafile separator ','
set size ratio -1
set xlabel 'x [mm]'
set ylabel 'y [mm]'
set cblabel 'pressure [kPa]'
set title 'Contact pressure'
set palette rgbformulae 33,13,10
plot 'footprint.csv' every ::1 using ($1*1000):($2*1000):($3/1000) with points pt 5 ps 1.2 palette notitle
