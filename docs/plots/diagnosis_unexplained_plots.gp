part = exists("ARGC") && ARGC > 0 ? ARG1 : ''
reset
set terminal pngcairo size 1100,560 font 'sans,10' noenhanced
set output 'diagnosis_unexplained_directions.png'.part
set multiplot layout 1,2 title 'MPA residual directions in the tangent plane (mdeg), colour: fuel fraction; circle: 2 sigma of noise'
set size ratio -1
set grid
set xlabel 'along X (mdeg)'
set ylabel 'along Y (mdeg)'
set palette rgb 33,13,10
set cbrange [0:1]
set cblabel 'fuel'
set object 1 circle at 0,0 size 2 fc rgb 'gray' lw 1.5 dt 2
set key top left
set title 'before: nominal model'
set xrange [-18.012:18.012]
set yrange [-18.012:18.012]
plot 'diagnosis_unexplained_rows.dat' u ($3==0?$4:1/0):5:1 w p pt 7 ps 1 lc palette t 'intact', '' u ($3==1?$4:1/0):5:1 w p pt 9 ps 1.2 lc palette t 'broken'
set title 'after: body_products (held-out)'
set xrange [-12.2321:12.2321]
set yrange [-12.2321:12.2321]
plot 'diagnosis_unexplained_rows.dat' u ($3==0?$7:1/0):8:1 w p pt 7 ps 1 lc palette t 'intact', '' u ($3==1?$7:1/0):8:1 w p pt 9 ps 1.2 lc palette t 'broken'
unset multiplot
unset object 1
set autoscale x
set autoscale y
reset
set terminal pngcairo size 1200,560 font 'sans,10' noenhanced
set output 'diagnosis_unexplained_vs_fuel_time.png'.part
set multiplot layout 1,2 title 'MPA residual size, before (nominal) and after (body_products, held-out)'
set grid
set logscale y
set format y '%g'
set ylabel 'residual angle (mdeg)'
set yrange [0.373938:25.0188]
set ytics ('0.5' 0.5, '1' 1, '2' 2, '5' 5, '10' 10, '20' 20)
set key below horizontal
set bmargin 7
floor = 1.41421
set xlabel 'fuel fill fraction'
set title 'against fuel'
plot 'diagnosis_unexplained_rows.dat' u ($3==0?$1:1/0):6 w p pt 6 ps 1 lc rgb '#d62728' t 'before, intact', '' u ($3==1?$1:1/0):6 w p pt 8 ps 1.1 lc rgb '#d62728' t 'before, broken', '' u ($3==0?$1:1/0):9 w p pt 7 ps 0.9 lc rgb '#1f77b4' t 'after, intact', '' u ($3==1?$1:1/0):9 w p pt 9 ps 1 lc rgb '#1f77b4' t 'after, broken', floor w l dt 2 lc rgb 'gray40' t 'noise alone: sigma sqrt(2)'
set xlabel 'time (units of the file)'
set title 'against time'
plot 'diagnosis_unexplained_rows.dat' u ($3==0?$2:1/0):6 w p pt 6 ps 1 lc rgb '#d62728' t 'before, intact', '' u ($3==1?$2:1/0):6 w p pt 8 ps 1.1 lc rgb '#d62728' t 'before, broken', '' u ($3==0?$2:1/0):9 w p pt 7 ps 0.9 lc rgb '#1f77b4' t 'after, intact', '' u ($3==1?$2:1/0):9 w p pt 9 ps 1 lc rgb '#1f77b4' t 'after, broken', floor w l dt 2 lc rgb 'gray40' t 'noise alone: sigma sqrt(2)'
unset multiplot
unset logscale y
reset
set terminal pngcairo size 1100,520 font 'sans,10' noenhanced
set output 'diagnosis_unexplained_candidates.png'.part
set multiplot layout 1,2 title 'Each effect alone on the nominal model (* beats noise; a shared colour: confused with each other)'
set grid x
set yrange [0.3:10.7]
set ytics 1 scale 0
unset key
set style fill solid 0.8 border -1
set palette defined (0 'gray70', 1 '#1f77b4', 2 '#d62728', 3 '#2ca02c', 4 '#9467bd', 5 '#ff7f0e')
set cbrange [0:5]
unset colorbox
set logscale x
set xlabel '-dBIC against the nominal model (log; 10: decisive)'
set arrow 1 from 10, graph 0 to 10, graph 1 nohead dt 2 lc rgb 'gray30'
set xrange [1:10000]
set title 'in-sample evidence'
plot 'diagnosis_unexplained_candidates.dat' u (sqrt($3)):1:(1):3:($1-0.35):($1+0.35):($4>0.5?$6:0):ytic(2) w boxxyerror lc palette, '' u ($3*1.25):1:(sprintf('dBIC %+.0f', $8)) w labels left font ',8'
unset arrow 1
unset logscale x
set xlabel 'held-out RMS shrink (%)'
set xrange [-100:100]
set title 'held-out rows (a bar cut at -100: its value written)'
set format y ''
plot 'diagnosis_unexplained_candidates.dat' u ($5/2):1:(0):($5<-100?-100:$5):($1-0.35):($1+0.35):6 w boxxyerror lc palette, '' u ($5<-100?-97:1/0):1:(sprintf('%.0f %%', $5)) w labels left font ',8'
unset multiplot
set format y '%g'
set autoscale x
set autoscale y
set ytics autofreq
reset
set terminal pngcairo size 940,780 font 'sans,10' noenhanced
set output 'diagnosis_unexplained_vs_break.png'.part
set multiplot layout 2,2 title 'MPA residual size against break location (before: nominal; after: body_products, held-out)'
set grid
set logscale y
set format y '%g'
set yrange [0.280454:166.792]
set ytics ('0.5' 0.5, '1' 1, '2' 2, '5' 5, '10' 10, '20' 20, '50' 50, '100' 100)
set ylabel 'residual (mdeg)'
set xlabel 'break location (m from the attachment)'
set key top left font ',8'
set title 'boom 1'
set xrange [0:60.079]
set arrow from 57, graph 0 to 57, graph 1 nohead dt 3 lc rgb 'gray40'
set label 'preamplifier >' at 57, graph 0.97 right font ',8' tc rgb 'gray30'
set arrow from 57.071, graph 0 to 57.071, graph 1 nohead dt 3 lc rgb 'gray40'
set label 'thin wire >' at 57.071, graph 0.9 right font ',8' tc rgb 'gray30'
set arrow from 58.821, graph 0 to 58.821, graph 1 nohead dt 3 lc rgb 'gray40'
set label 'sphere >' at 58.821, graph 0.83 right font ',8' tc rgb 'gray30'
plot 'diagnosis_unexplained_breaks.dat' index 0 u ($2==0?$1:1/0):3 w p pt 8 lc rgb '#d62728' t 'before, severed', '' index 0 u ($2==1?$1:1/0):3 w p pt 4 lc rgb '#d62728' t 'before, undeployed', '' index 0 u ($2==0?$1:1/0):4 w p pt 9 lc rgb '#1f77b4' t 'after, severed', '' index 0 u ($2==1?$1:1/0):4 w p pt 5 lc rgb '#1f77b4' t 'after, undeployed', 1.41421 w l dt 2 lc rgb 'gray40' t 'noise alone'
unset arrow
unset label
set title 'boom 2'
set xrange [0:60.079]
set arrow from 57, graph 0 to 57, graph 1 nohead dt 3 lc rgb 'gray40'
set label 'preamplifier >' at 57, graph 0.97 right font ',8' tc rgb 'gray30'
set arrow from 57.071, graph 0 to 57.071, graph 1 nohead dt 3 lc rgb 'gray40'
set label 'thin wire >' at 57.071, graph 0.9 right font ',8' tc rgb 'gray30'
set arrow from 58.821, graph 0 to 58.821, graph 1 nohead dt 3 lc rgb 'gray40'
set label 'sphere >' at 58.821, graph 0.83 right font ',8' tc rgb 'gray30'
plot 'diagnosis_unexplained_breaks.dat' index 1 u ($2==0?$1:1/0):3 w p pt 8 lc rgb '#d62728' t 'before, severed', '' index 1 u ($2==1?$1:1/0):3 w p pt 4 lc rgb '#d62728' t 'before, undeployed', '' index 1 u ($2==0?$1:1/0):4 w p pt 9 lc rgb '#1f77b4' t 'after, severed', '' index 1 u ($2==1?$1:1/0):4 w p pt 5 lc rgb '#1f77b4' t 'after, undeployed', 1.41421 w l dt 2 lc rgb 'gray40' t 'noise alone'
unset arrow
unset label
set title 'boom 3'
set xrange [0:60.079]
set arrow from 57, graph 0 to 57, graph 1 nohead dt 3 lc rgb 'gray40'
set label 'preamplifier >' at 57, graph 0.97 right font ',8' tc rgb 'gray30'
set arrow from 57.071, graph 0 to 57.071, graph 1 nohead dt 3 lc rgb 'gray40'
set label 'thin wire >' at 57.071, graph 0.9 right font ',8' tc rgb 'gray30'
set arrow from 58.821, graph 0 to 58.821, graph 1 nohead dt 3 lc rgb 'gray40'
set label 'sphere >' at 58.821, graph 0.83 right font ',8' tc rgb 'gray30'
plot 'diagnosis_unexplained_breaks.dat' index 2 u ($2==0?$1:1/0):3 w p pt 8 lc rgb '#d62728' t 'before, severed', '' index 2 u ($2==1?$1:1/0):3 w p pt 4 lc rgb '#d62728' t 'before, undeployed', '' index 2 u ($2==0?$1:1/0):4 w p pt 9 lc rgb '#1f77b4' t 'after, severed', '' index 2 u ($2==1?$1:1/0):4 w p pt 5 lc rgb '#1f77b4' t 'after, undeployed', 1.41421 w l dt 2 lc rgb 'gray40' t 'noise alone'
unset arrow
unset label
set title 'boom 4'
set xrange [0:60.079]
set arrow from 57, graph 0 to 57, graph 1 nohead dt 3 lc rgb 'gray40'
set label 'preamplifier >' at 57, graph 0.97 right font ',8' tc rgb 'gray30'
set arrow from 57.071, graph 0 to 57.071, graph 1 nohead dt 3 lc rgb 'gray40'
set label 'thin wire >' at 57.071, graph 0.9 right font ',8' tc rgb 'gray30'
set arrow from 58.821, graph 0 to 58.821, graph 1 nohead dt 3 lc rgb 'gray40'
set label 'sphere >' at 58.821, graph 0.83 right font ',8' tc rgb 'gray30'
plot 'diagnosis_unexplained_breaks.dat' index 3 u ($2==0?$1:1/0):3 w p pt 8 lc rgb '#d62728' t 'before, severed', '' index 3 u ($2==1?$1:1/0):3 w p pt 4 lc rgb '#d62728' t 'before, undeployed', '' index 3 u ($2==0?$1:1/0):4 w p pt 9 lc rgb '#1f77b4' t 'after, severed', '' index 3 u ($2==1?$1:1/0):4 w p pt 5 lc rgb '#1f77b4' t 'after, undeployed', 1.41421 w l dt 2 lc rgb 'gray40' t 'noise alone'
unset arrow
unset label
unset multiplot
