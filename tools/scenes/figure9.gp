# The counterpart of the paper's Figure 9 (section 4): solution time of one
# position-update QP against the number of close pairs, log-log, with the
# exponent b of a least-squares fit t = a n^b on the logarithms.
#   gnuplot -e "in='out/efficiency/qps.csv'; out='docs/images/figure9.svg'" tools/scenes/figure9.gp
# `in` is the CSV of `oba bench efficiency --release 10:9 --qp-log FILE`
# (columns frame,stage,variables,constraints,pairs,iterations,seconds,status).
if (!exists("in")) in = 'out/efficiency/qps.csv'
if (!exists("out")) out = 'docs/images/figure9.svg'
set datafile separator ','
# Position QPs with at least one close pair; everything else is skipped.
lx(c) = (strcol(2) eq 'position' && column(5) > 0) ? log(column(5)) : NaN
ly(c) = (strcol(2) eq 'position' && column(5) > 0) ? log(column(7)) : NaN
f(x) = la + b * x
la = -10; b = 1
set fit quiet
set fit logfile '/dev/null'
fit f(x) in using (lx(0)):(ly(0)) via la, b
set terminal svg size 720,480 dynamic font 'Helvetica,13'
set output out
set logscale xy
set xlabel 'close pairs n'
set ylabel 'seconds per position QP'
set key top left
set grid
set title sprintf('Position update, one QP vs close pairs: t = %.2g n^{%.2f}', exp(la), b)
plot in using ((strcol(2) eq 'position' && column(5) > 0) ? column(5) : NaN):7 skip 1 with points pt 7 ps 0.4 lc rgb '#1f77b4' title 'QP (efficiency experiment)', \
     exp(la) * x**b with lines lw 2 lc rgb '#d62728' title sprintf('fit, exponent %.2f', b)
print sprintf('exponent %.3f, a = %.3g', b, exp(la))
