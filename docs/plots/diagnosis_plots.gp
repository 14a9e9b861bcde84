set terminal pngcairo size 900,560 font 'sans,10' noenhanced
set grid
set key top left
set ylabel 'residual angle (deg)'
floor = 0.00141421
set output 'docs/plots/diagnosis_vs_fuel.png'
set title 'MPA residual vs fuel fraction: nominal vs nominal + body_cm_offset (held-out)'
set xlabel 'fuel fill fraction'
plot 'docs/plots/diagnosis_residuals.dat' u 2:5 w p pt 7 ps 0.8 t 'before (nominal)', '' u 2:6 w p pt 5 ps 0.8 t 'after', floor w l dt 2 lc rgb 'gray' t 'noise floor sigma*sqrt(2)'
set output 'docs/plots/diagnosis_vs_break.png'
set title 'MPA residual vs break location (broken rows): before and after body_cm_offset'
set xlabel 'break location along the boom (m from the attachment)'
plot 'docs/plots/diagnosis_residuals.dat' u ($3>0?$4:1/0):5 w p pt 7 ps 0.8 t 'before (nominal)', '' u ($3>0?$4:1/0):6 w p pt 5 ps 0.8 t 'after', floor w l dt 2 lc rgb 'gray' t 'noise floor'
