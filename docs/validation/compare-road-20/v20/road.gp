set terminal pngcairo size 1000,700
set output 'road.png'
set datafile separator ','
set multiplot layout 2,1 title 'road at 20 m/s: nonlinear roll vs linear patch model'
set grid
set ylabel 'Fz [N]'
plot 'road.csv' every ::1 using 1:3 with lines lw 2 title 'nonlinear', '' every ::1 using 1:($5+3999.71258) with lines lw 2 title 'linear (+ the nonlinear mean)'
set ylabel 'Fx [N]'
set xlabel 't [s]'
plot 'road.csv' every ::1 using 1:2 with lines lw 2 title 'nonlinear', '' every ::1 using 1:($4+-30.6930288) with lines lw 2 title 'linear (+ the nonlinear mean)'
unset multiplot
