set terminal pngcairo size 1000,900
set output 'poster.png'
set datafile separator ','
set multiplot layout 3,1 title 'poster, 0 m/s: nonlinear H1 vs linear G'
set grid
set xrange [0:300]
set logscale y
set ylabel '|Fz / z| [N/m]'
plot 'h1.csv' every ::1 using 1:2 with lines lw 2 title 'H1 nonlinear', '' every ::1 using 1:5 with lines lw 2 title 'G linear', '' every ::1 using 1:7 with lines dt 2 title 'H1 of the linear model'
set ylabel '|Fx / z| [N/m]'
plot 'h1.csv' every ::1 using 1:9 with lines lw 2 title 'H1 nonlinear', '' every ::1 using 1:12 with lines lw 2 title 'G linear', '' every ::1 using 1:14 with lines dt 2 title 'H1 of the linear model'
unset logscale y
set yrange [0:1.05]
set ylabel 'coherence'
set xlabel 'f [Hz]'
plot 'h1.csv' every ::1 using 1:4 with lines lw 2 title 'Fz', '' every ::1 using 1:11 with lines lw 2 title 'Fx'
unset multiplot
