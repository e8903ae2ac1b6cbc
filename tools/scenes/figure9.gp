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
# The fit uses the QPs the interior-point method solved to optimality: one
# stopped by the solver's iteration limit measures the limit, not the
# problem, and one solved from the last QP's active set (0 iterations,
# qp::polish_guess) a few factorisations; both are drawn apart.
pos(c) = strcol(2) eq 'position' && column(5) > 0
ok(c) = pos(0) && strcol(8) eq 'optimal' && column(6) > 0
guessed(c) = pos(0) && strcol(8) eq 'optimal' && column(6) == 0
lx(c) = ok(0) ? log(column(5)) : NaN
ly(c) = ok(0) ? log(column(7)) : NaN
f(x) = la + b * x
la = -10; b = 1
set fit quiet
set fit logfile '/dev/null'
fit f(x) in using (lx(0)):(ly(0)) via la, b
if (out[strlen(out)-3:] eq 'png') { set terminal pngcairo size 900,600 font 'Helvetica,12' } else { set terminal svg size 720,480 dynamic font 'Helvetica,13' }
set output out
set logscale xy
set xlabel 'close pairs n'
set ylabel 'seconds per position QP'
set key top left
set grid
set title sprintf('Position update, one QP vs close pairs: t = %.2g n^{%.2f}', exp(la), b)
plot in using (ok(0) ? column(5) : NaN):7 skip 1 with points pt 7 ps 0.4 lc rgb '#1f77b4' title 'position QP, optimal', \
     in using (guessed(0) ? column(5) : NaN):7 skip 1 with points pt 5 ps 0.4 lc rgb '#2ca02c' title 'position QP, from the last active set', \
     in using ((pos(0) && !ok(0) && !guessed(0)) ? column(5) : NaN):7 skip 1 with points pt 6 ps 0.6 lc rgb '#999999' title 'position QP, stopped (iteration limit)', \
     exp(la) * x**b with lines lw 2 lc rgb '#d62728' title sprintf('fit, exponent %.2f', b)
print sprintf('exponent %.3f, a = %.3g', b, exp(la))
