# Figures of midair_restitution_peak (thesis ch. 7: figs. 7.5-7.8, 7.11, 7.13-7.19, 7.21a), each
# with the thesis' curve or number on it. The profiles are drawn at the largest theta run (the
# thesis' 0.44 in paper and thesis; 0.2 in ci) and fig. 7.6 at theta = 0.32 when it was run.
# Usage: gnuplot -e "dir='build/cases/midair_restitution_peak/ci'" plots/midair_restitution_peak.gp
if (!exists("dir")) dir = 'build/cases/midair_restitution_peak/ci'
set datafile separator "\t"
set datafile commentschars "#"
set termoption noenhanced

result(key) = system("awk -F'\t' '$1 == \"".key."\" {print $2}' ".dir."/results.tsv")
has(key) = result(key) ne "" && result(key) ne "nan" && result(key) ne "-nan"
thetas = system("awk -F'\t' '!/^#/ && NF > 1 {print $1 + 0}' ".dir."/flux_vs_e.tsv | sort -g | uniq | tr '\n' ' '")
lt = real(word(thetas, words(thetas)))   # the theta of the profiles
has32 = strstrt(thetas, "0.32") > 0
# e = -1 in the tables: mid-air collisions off
is(th, e, want) = abs(th - lt) < 1e-9 && abs(e - want) < 1e-9
cls(want) = want < 0 ? "off" : sprintf("e = %.2g", want)

do for [term in "pngcairo svg"] {
  ext = (term eq "svg") ? "svg" : "png"
  if (term eq "svg") { set terminal svg size 800,560 dynamic } else { set terminal pngcairo size 800,560 }
  set termoption noenhanced
  set format x "%g"; set format y "%g"  # log axes: 1e-05, not 0.000010

  # figs. 7.7, 7.8: the saturated flux against e at each theta, the "off" flux as a line
  set output dir.'/flux_vs_e.'.ext
  set title "saturated flux against the mid-air restitution e\n(thesis fig. 7.8: a peak at e = 0.7-0.75; dashed: off)"
  set xlabel "mid-air restitution e"; set ylabel "q~"; set key top left; set xrange [0.45:1.05]; set logscale y
  set object 1 rect from 0.7, graph 0 to 0.75, graph 1 fc rgb "#ffe0b0" fs solid 0.5 behind
  plot for [i=1:words(thetas)] dir.'/flux_vs_e.tsv' using ($1 == real(word(thetas, i)) && $2 >= 0 ? $2 : NaN):3:4 \
         with yerrorlines lc i pt 7 title "theta = ".word(thetas, i), \
       for [i=1:words(thetas)] dir.'/flux_vs_e.tsv' using (0.45):($1 == real(word(thetas, i)) && $2 < 0 ? $3 : NaN):(1.05):(0) \
         with vectors nohead dt 2 lc i title "theta = ".word(thetas, i)." off"
  unset object 1; unset logscale y; set xrange [*:*]

  # fig. 7.7: with (e = 0.7, 1.0) and without mid-air collisions against theta; the thesis' "about twice"
  set output dir.'/flux_vs_theta.'.ext
  set title "saturated flux against theta\n(thesis fig. 7.7: e = 0.7 above off at every theta, about twice)"
  set xlabel "theta"; set ylabel "q~"; set key top left
  plot dir.'/flux_vs_e.tsv' using ($2 == 0.7 ? $1 : NaN):3:4 with yerrorlines pt 7 title "e = 0.7", \
       '' using ($2 == 1.0 ? $1 : NaN):3:4 with yerrorlines pt 5 title "e = 1.0", \
       '' using ($2 < 0 ? $1 : NaN):3:4 with yerrorlines pt 9 title "off", \
       '' using ($2 < 0 ? $1 : NaN):(2*$3) with lines dt 2 title "2 x off (the thesis' doubling)"

  # figs. 7.5, 7.6: concentration profiles
  set output dir.'/concentration.'.ext
  set title sprintf("concentration at theta = %g (thesis fig. 7.5: with collisions above without)", lt)
  set xlabel "concentration (kg/m^3)"; set ylabel "y - h0 (D)"; set logscale x; set key top right; set yrange [0:*]
  plot for [w in "0.7 1.0 -1"] dir.'/profiles.tsv' using (is($1, $2, real(w)) && $4 > 0 ? $4 : NaN):3 with lines lw 2 title cls(real(w))
  if (has32) {
    set output dir.'/concentration_0.32.'.ext
    set title "concentration at theta = 0.32 (thesis fig. 7.6: highest for e = 1.0)"
    plot for [w in "0.5 0.7 1.0"] dir.'/profiles.tsv' using ($1 == 0.32 && abs($2 - real(w)) < 1e-9 && $4 > 0 ? $4 : NaN):3 with lines lw 2 title cls(real(w))
  }
  unset logscale x

  # fig. 7.11: <v_x> against height for every e
  set output dir.'/mean_vx.'.ext
  set title sprintf("<v_x> at theta = %g (thesis fig. 7.11: falls with e)", lt)
  set xlabel "<v_x> (m/s)"; set ylabel "y - h0 (D)"
  plot for [w in "0.5 0.6 0.7 0.75 0.8 0.9 1.0 -1"] dir.'/profiles.tsv' using (is($1, $2, real(w)) && $5 > 0 ? $5 : NaN):3 with lines title cls(real(w))

  # fig. 7.15: granular temperature (eq. 7.1); the thesis' peak near y = 50 D (from the wall)
  set output dir.'/temperature.'.ext
  set title sprintf("granular temperature at theta = %g\n(thesis fig. 7.15: e = 1.0 above 0.7, peak near y = 50 D)", lt)
  set xlabel "T (rho_s D^3 g D)"; set ylabel "y (D, from the wall)"; set logscale x
  set arrow 1 from graph 0, first 50 to graph 1, first 50 nohead dt 2
  plot for [w in "0.7 1.0 -1"] dir.'/granular_profiles.tsv' using (is($1, $2, real(w)) && $5 >= 1 ? $6 : NaN):3 with lines lw 2 title cls(real(w))
  unset arrow 1

  # figs. 7.13, 7.14: alignment and anisotropy
  set output dir.'/alignment.'.ext
  set title sprintf("velocity-angle variance sigma_alpha^2 at theta = %g\n(thesis fig. 7.13: larger near the bed for e = 1.0)", lt)
  set xlabel "sigma_alpha^2 (rad^2)"; set ylabel "y - h0 (D)"; unset logscale x
  plot for [w in "0.7 1.0 -1"] dir.'/granular_profiles.tsv' using (is($1, $2, real(w)) && $5 >= 1 ? $9 : NaN):4 with lines lw 2 title cls(real(w))
  set output dir.'/anisotropy.'.ext
  set title sprintf("anisotropy a = T_y/T_x at theta = %g\n(thesis fig. 7.14: lower near the bed for e = 0.7)", lt)
  set xlabel "T_y / T_x"; set logscale x
  plot for [w in "0.7 1.0 -1"] dir.'/granular_profiles.tsv' using (is($1, $2, real(w)) && $5 >= 1 ? $10 : NaN):4 with lines lw 2 title cls(real(w))
  unset logscale x

  # fig. 7.21a: energy flux per area (eq. 7.5 per the slice's volume, README); Pasini and Jenkins' -1.1
  set output dir.'/energy_flux.'.ext
  set title sprintf("energy flux per area E(y) at theta = %g\n(thesis fig. 7.21a: Pasini & Jenkins -1.1)", lt)
  set xlabel "E / (rho_s (g D)^(3/2))"; set ylabel "y - h0 (D)"; set yrange [-5:40]
  set arrow 2 from -1.1, graph 0 to -1.1, graph 1 nohead dt 2
  plot for [w in "0.7 1.0 -1"] dir.'/granular_profiles.tsv' using (is($1, $2, real(w)) ? $12 : NaN):4 with lines lw 2 title cls(real(w))
  unset arrow 2; set yrange [*:*]

  # fig. 7.16: T_max against theta with our power laws and the thesis' exponents
  set output dir.'/temperature_max.'.ext
  set title "T_max against theta\n(thesis fig. 7.16: ~ theta^(1/2) for e = 0.7, ~ theta for e = 1)"
  set xlabel "theta"; set ylabel "T_max"; set logscale xy; set key top left
  if (has("temperature_max_exponent_e0.700") && has("temperature_max_exponent_e1.000")) {
    n7 = real(result("temperature_max_exponent_e0.700")); c7 = real(result("temperature_max_prefactor_e0.700"))
    n1 = real(result("temperature_max_exponent_e1.000")); c1 = real(result("temperature_max_prefactor_e1.000"))
    plot dir.'/temperature_max.tsv' using 1:($2 == 0.7 ? $3 : NaN) with points pt 7 title "e = 0.7", \
         '' using 1:($2 == 1.0 ? $3 : NaN) with points pt 5 title "e = 1.0", \
         [0.08:0.5] c7*x**n7 with lines title sprintf("ours e = 0.7: theta^%.2f", n7), \
         [0.08:0.5] c1*x**n1 with lines title sprintf("ours e = 1.0: theta^%.2f", n1), \
         [0.08:0.5] c7*0.44**(n7-0.5)*x**0.5 with lines dt 2 title "thesis theta^0.5 (through ours at 0.44)", \
         [0.08:0.5] c1*0.44**(n1-1.0)*x with lines dt 2 title "thesis theta^1 (through ours at 0.44)"
  } else {
    plot dir.'/temperature_max.tsv' using 1:3 with points pt 7 title "T_max (too few theta to fit)"
  }
  unset logscale xy

  # fig. 7.17: the max-height pdf with our fits and the thesis' (decay rates compared, not prefactors)
  set output dir.'/hop_pdf.'.ext
  set title sprintf("max-height pdf at theta = %g\n(thesis fig. 7.17; compare decay rates, not prefactors)", lt)
  set xlabel "max height above h0 (D)"; set ylabel "pdf (1/D)"; set logscale y; set key top right
  plot for [w in "0.7 -1"] dir.'/hop_pdf.tsv' using (is($1, $2, real(w)) ? $3 : NaN):4:5 with yerrorbars pt 7 title cls(real(w)), \
       [0:120] 0.041*exp(-0.052*x) with lines dt 2 title "thesis, off: 0.041 exp(-0.052 h)", \
       [0:120] 0.6365*exp(-0.15*x) + 0.02*exp(-0.026*x) with lines dt 4 title "thesis, with collisions: 0.6365 exp(-0.15 h) + 0.02 exp(-0.026 h)"
  unset logscale y

  # fig. 7.18: flight time against max height
  set output dir.'/flight_time.'.ext
  set title sprintf("flight time against max height at theta = %g (thesis fig. 7.18)", lt)
  set xlabel "max height above h0 (D)"; set ylabel "flight time (s)"; set key top left
  plot for [w in "0.7 -1"] dir.'/flight_time.tsv' using (is($1, $2, real(w)) ? $3 : NaN):5:6 with yerrorbars pt 7 title cls(real(w))

  # fig. 7.19: sheet flow, leapers and saltons against theta
  set output dir.'/flux_shares.'.ext
  set title "flux by layer for e = 0.7 (thesis fig. 7.19: saltons carry the most)"
  set xlabel "theta"; set ylabel "q (kg/(m s))"; set key top left
  plot dir.'/flux_shares.tsv' using 1:3 with linespoints title "sheet flow (y < h0)", \
       '' using 1:4 with linespoints title "leapers (soft bed)", '' using 1:5 with linespoints title "saltons (above the soft bed)"

  # collision counts
  set output dir.'/midair_collisions.'.ext
  set title sprintf("mid-air collisions per grain and second at theta = %g", lt)
  set xlabel "collisions per grain and second"; set ylabel "y - h0 (D)"; set logscale x
  plot for [w in "0.5 0.7 1.0"] dir.'/midair_collisions.tsv' using (is($1, $2, real(w)) && $4 >= 0.05 && $5 > 0 ? $5 : NaN):3 with lines lw 2 title cls(real(w))
  unset logscale x
}
