* Encoding: UTF-8.
* PersonaLab: the report's Tables 2-5 from this export folder alone, in SPSS syntax (PSPP too).
*
* Run it in the export folder:   pspp analysis.sps      (in SPSS: open it, Run > All).
* It reads data.sav and writes sps_table2_poles.csv, sps_table3_conditions.csv,
* sps_table4_anova.csv and sps_table5_cross.csv with the report's columns.
*
* Conventions, as the report's (and analysis.R's):
*  - excluded sessions are left out, and so are pilot sessions (delete the SELECT IF on pilot
*    below to keep them, as the report's --include-pilot does) and the sessions of participants
*    who dropped out (delete the SELECT IF on dropped_out, as --include-dropouts does);
*  - poles come from the weights: w >= 1/3 is the high pole, w <= -1/3 the low pole;
*  - Mann-Whitney U of G1 (= R's W), p two-sided from the normal approximation with tie and
*    continuity correction; r = |Z| / sqrt(n1 + n2) (Z without continuity correction);
*    rank_biserial = 1 - 2 U / (n1 n2);
*  - the paired Wilcoxon on each participant's mean rating under the low and the high pole:
*    V = sum of the positive ranks of high - low, zero differences dropped, normal
*    approximation with continuity correction; matched-pairs rank-biserial;
*  - Holm over all rows of a table; Table 4: one-way ANOVA across the combinations.
* One difference: where a comparison has no ties and both groups are smaller than 50 (paired:
* fewer than 50 non-zero differences, no ties) the report, like R, gives the exact p, which SPSS
* syntax cannot compute; this file's p there is the normal approximation. With averaged Likert
* scores ties are the rule, so this is rare; the tests check that everything else agrees.
* Table 3 compares the not_speaking and the speaking condition.

GET FILE='data.sav'.
RECODE extraversion agreeableness conscientiousness emotional_stability openness (-9=SYSMIS).
SELECT IF (excluded = 0).
SELECT IF (pilot = 0).
SELECT IF (dropped_out = 0).

STRING pole_E pole_A pole_C (A2).
IF (w_c >= 1/3) pole_C = 'HC'.
IF (w_c <= -1/3) pole_C = 'LC'.
IF (w_e >= 1/3) pole_E = 'HE'.
IF (w_e <= -1/3) pole_E = 'LE'.
IF (w_a >= 1/3) pole_A = 'HA'.
IF (w_a <= -1/3) pole_A = 'LA'.
NUMERIC cond_order (F2.0).
COMPUTE cond_order = 3.
IF (condition = 'not_speaking') cond_order = 1.
IF (condition = 'speaking') cond_order = 2.
STRING combo_E combo_A combo_C (A8).
DO IF (pole_C = '' AND pole_A = '').
COMPUTE combo_E = 'neutral'.
ELSE IF (pole_C = '').
COMPUTE combo_E = pole_A.
ELSE IF (pole_A = '').
COMPUTE combo_E = pole_C.
ELSE.
COMPUTE combo_E = CONCAT(RTRIM(pole_C), '+', RTRIM(pole_A)).
END IF.
DO IF (pole_C = '' AND pole_E = '').
COMPUTE combo_A = 'neutral'.
ELSE IF (pole_C = '').
COMPUTE combo_A = pole_E.
ELSE IF (pole_E = '').
COMPUTE combo_A = pole_C.
ELSE.
COMPUTE combo_A = CONCAT(RTRIM(pole_C), '+', RTRIM(pole_E)).
END IF.
DO IF (pole_E = '' AND pole_A = '').
COMPUTE combo_C = 'neutral'.
ELSE IF (pole_E = '').
COMPUTE combo_C = pole_A.
ELSE IF (pole_A = '').
COMPUTE combo_C = pole_E.
ELSE.
COMPUTE combo_C = CONCAT(RTRIM(pole_E), '+', RTRIM(pole_A)).
END IF.
* One case per session, displayed trait (trait_i: 1 E, 2 A, 3 C) and dependent (dv_i: the five
* scores in order), written to a scratch file the script erases at the end.
VECTOR pv = pole_E TO pole_C.
VECTOR cv = combo_E TO combo_C.
VECTOR sc = extraversion TO openness.
STRING pole (A2) /combo (A8).
LOOP trait_i = 1 TO 3.
DO IF (pv(trait_i) <> '').
COMPUTE pole = pv(trait_i).
COMPUTE combo = cv(trait_i).
LOOP dv_i = 1 TO 5.
COMPUTE y = sc(dv_i).
XSAVE OUTFILE='sps_long.sav' /KEEP=participant condition cond_order trait_i dv_i pole combo y.
END LOOP.
END IF.
END LOOP.
EXECUTE.
GET FILE='sps_long.sav'.
SELECT IF NOT MISSING(y).
EXECUTE.
DATASET NAME long.

* ---- Tables 2 and 5: low vs high pole of each trait, per condition (tbl 2: the trait itself,
* ---- tbl 5: the other BFI traits).
DATASET COPY poles.
DATASET ACTIVATE poles.
COMPUTE tbl = 5.
IF (dv_i = trait_i) tbl = 2.
COMPUTE g = 1.
IF (SUBSTR(pole, 1, 1) = 'H') g = 2.
EXECUTE.
DATASET COPY pairs.
DATASET ACTIVATE poles.

* Mann-Whitney U per (table, trait, condition, dependent).
SORT CASES BY tbl trait_i cond_order condition dv_i.
RANK y BY tbl trait_i cond_order condition dv_i /RANK INTO ry.
EXECUTE.
SORT CASES BY tbl trait_i cond_order condition dv_i y.
AGGREGATE OUTFILE=* MODE=ADDVARIABLES /BREAK=tbl trait_i cond_order condition dv_i y /t=N.
EXECUTE.
COMPUTE tt = t * t - 1.
COMPUTE r_in1 = ry * (g = 1).
IF (g = 1) y1 = y.
IF (g = 2) y2 = y.
AGGREGATE OUTFILE=* /BREAK=tbl trait_i cond_order condition dv_i
  /g1_mean=MEAN(y1) /g1_median=MEDIAN(y1) /g1_sd=SD(y1) /g1_n=N(y1)
  /g2_mean=MEAN(y2) /g2_median=MEDIAN(y2) /g2_sd=SD(y2) /g2_n=N(y2)
  /r1=SUM(r_in1) /ties=SUM(tt).
COMPUTE n = g1_n + g2_n.
DO IF (g1_n > 0 AND g2_n > 0).
COMPUTE u = r1 - g1_n * (g1_n + 1) / 2.
COMPUTE mu = g1_n * g2_n / 2.
COMPUTE sigma = SQRT(g1_n * g2_n / 12 * ((n + 1) - ties / (n * (n - 1)))).
COMPUTE rank_biserial = 1 - 2 * u / (g1_n * g2_n).
DO IF (sigma > 0).
COMPUTE p = MIN(1, 2 * CDF.NORMAL(-(MAX(u, g1_n * g2_n - u) - mu - 0.5) / sigma, 0, 1)).
COMPUTE r = ABS(u - mu) / sigma / SQRT(n).
ELSE.
COMPUTE p = 1.
END IF.
END IF.
* Holm within each table: k-th smallest of m p values times (m - k + 1), running maximum.
SORT CASES BY tbl.
AGGREGATE OUTFILE=* MODE=ADDVARIABLES /BREAK=tbl /m=N(p).
EXECUTE.
SORT CASES BY tbl p.
DO IF ($CASENUM = 1).
COMPUTE k = 0.
COMPUTE pmax = 0.
ELSE IF (tbl <> LAG(tbl)).
COMPUTE k = 0.
COMPUTE pmax = 0.
ELSE.
COMPUTE k = LAG(k).
COMPUTE pmax = LAG(pmax).
END IF.
DO IF NOT MISSING(p).
COMPUTE k = k + 1.
COMPUTE pmax = MAX(pmax, (m - k + 1) * p).
COMPUTE p_holm = MIN(1, pmax).
END IF.
SORT CASES BY tbl trait_i cond_order condition dv_i.
DATASET NAME mwu.

* Paired Wilcoxon on each participant's mean under the low and the high pole.
DATASET ACTIVATE pairs.
AGGREGATE OUTFILE=* /BREAK=tbl trait_i cond_order condition dv_i participant g /ym=MEAN(y).
IF (g = 1) lo = ym.
IF (g = 2) hi = ym.
AGGREGATE OUTFILE=* /BREAK=tbl trait_i cond_order condition dv_i participant /low=MAX(lo) /high=MAX(hi).
SELECT IF (NOT MISSING(low) AND NOT MISSING(high)).
SORT CASES BY tbl trait_i cond_order condition dv_i.
AGGREGATE OUTFILE=* MODE=ADDVARIABLES /BREAK=tbl trait_i cond_order condition dv_i /wilcoxon_n=N.
EXECUTE.
COMPUTE d = high - low.
SELECT IF (d <> 0).
COMPUTE ad = ABS(d).
SORT CASES BY tbl trait_i cond_order condition dv_i.
RANK ad BY tbl trait_i cond_order condition dv_i /RANK INTO rk.
EXECUTE.
SORT CASES BY tbl trait_i cond_order condition dv_i ad.
AGGREGATE OUTFILE=* MODE=ADDVARIABLES /BREAK=tbl trait_i cond_order condition dv_i ad /t=N.
EXECUTE.
COMPUTE tt = t * t - 1.
COMPUTE rplus = rk * (d > 0).
COMPUTE rminus = rk * (d < 0).
AGGREGATE OUTFILE=* /BREAK=tbl trait_i cond_order condition dv_i
  /wilcoxon_n=FIRST(wilcoxon_n) /cnt=N /rp=SUM(rplus) /rm=SUM(rminus) /wties=SUM(tt).
COMPUTE wilcoxon_w = rp.
COMPUTE se = SQRT((cnt * (cnt + 1) * (2 * cnt + 1) - wties / 2) / 24).
COMPUTE z = (rp - cnt * (cnt + 1) / 4) / se.
COMPUTE z = z - ((z > 0) - (z < 0)) * 0.5 / se.
COMPUTE wilcoxon_p = MIN(1, 2 * CDF.NORMAL(-ABS(z), 0, 1)).
COMPUTE wilcoxon_rbc = (rp - rm) / (rp + rm).
SORT CASES BY tbl.
AGGREGATE OUTFILE=* MODE=ADDVARIABLES /BREAK=tbl /m=N(wilcoxon_p).
EXECUTE.
SORT CASES BY tbl wilcoxon_p.
DO IF ($CASENUM = 1).
COMPUTE k = 0.
COMPUTE pmax = 0.
ELSE IF (tbl <> LAG(tbl)).
COMPUTE k = 0.
COMPUTE pmax = 0.
ELSE.
COMPUTE k = LAG(k).
COMPUTE pmax = LAG(pmax).
END IF.
DO IF NOT MISSING(wilcoxon_p).
COMPUTE k = k + 1.
COMPUTE pmax = MAX(pmax, (m - k + 1) * wilcoxon_p).
COMPUTE wilcoxon_p_holm = MIN(1, pmax).
END IF.
SORT CASES BY tbl trait_i cond_order condition dv_i.
MATCH FILES /FILE=mwu /FILE=* /BY tbl trait_i cond_order condition dv_i
  /KEEP=tbl trait_i cond_order condition dv_i g1_mean TO g2_n u p r rank_biserial p_holm
  wilcoxon_w wilcoxon_p wilcoxon_n wilcoxon_rbc wilcoxon_p_holm.
STRING trait dependent (A20) /g1 g2 (A2).
IF (trait_i = 1) trait = 'extraversion'.
IF (trait_i = 2) trait = 'agreeableness'.
IF (trait_i = 3) trait = 'conscientiousness'.
IF (dv_i = 1) dependent = 'extraversion'.
IF (dv_i = 2) dependent = 'agreeableness'.
IF (dv_i = 3) dependent = 'conscientiousness'.
IF (dv_i = 4) dependent = 'emotional_stability'.
IF (dv_i = 5) dependent = 'openness'.
COMPUTE g1 = CONCAT('L', SUBSTR('EAC', trait_i, 1)).
COMPUTE g2 = CONCAT('H', SUBSTR('EAC', trait_i, 1)).
EXECUTE.
DATASET NAME poletests.
DATASET COPY t2.
DATASET ACTIVATE t2.
SELECT IF (tbl = 2).
SAVE TRANSLATE /OUTFILE='sps_table2_poles.csv' /TYPE=CSV /REPLACE /FIELDNAMES
  /KEEP=trait condition g1 g2 g1_mean g1_median g1_sd g1_n g2_mean g2_median g2_sd g2_n
  u p r rank_biserial p_holm wilcoxon_w wilcoxon_p wilcoxon_n wilcoxon_rbc wilcoxon_p_holm.
DATASET ACTIVATE poletests.
SELECT IF (tbl = 5).
SAVE TRANSLATE /OUTFILE='sps_table5_cross.csv' /TYPE=CSV /REPLACE /FIELDNAMES
  /KEEP=trait dependent condition g1 g2 g1_mean g1_median g1_sd g1_n g2_mean g2_median g2_sd g2_n
  u p r rank_biserial p_holm wilcoxon_w wilcoxon_p wilcoxon_n wilcoxon_rbc wilcoxon_p_holm.

* ---- Table 3: each pole, not_speaking (G1) vs speaking (G2), on its own trait.
DATASET ACTIVATE long.
DATASET COPY t3.
DATASET ACTIVATE t3.
SELECT IF (dv_i = trait_i AND cond_order <= 2).
COMPUTE pole_i = 1 + (pole = 'LE') + 2 * (pole = 'HA') + 3 * (pole = 'LA') + 4 * (pole = 'HC') + 5 * (pole = 'LC').
COMPUTE g = cond_order.
SORT CASES BY pole_i.
RANK y BY pole_i /RANK INTO ry.
EXECUTE.
SORT CASES BY pole_i y.
AGGREGATE OUTFILE=* MODE=ADDVARIABLES /BREAK=pole_i y /t=N.
EXECUTE.
COMPUTE tt = t * t - 1.
COMPUTE r_in1 = ry * (g = 1).
IF (g = 1) y1 = y.
IF (g = 2) y2 = y.
AGGREGATE OUTFILE=* /BREAK=pole_i /trait_i=FIRST(trait_i)
  /g1_mean=MEAN(y1) /g1_median=MEDIAN(y1) /g1_sd=SD(y1) /g1_n=N(y1)
  /g2_mean=MEAN(y2) /g2_median=MEDIAN(y2) /g2_sd=SD(y2) /g2_n=N(y2)
  /r1=SUM(r_in1) /ties=SUM(tt).
COMPUTE n = g1_n + g2_n.
DO IF (g1_n > 0 AND g2_n > 0).
COMPUTE u = r1 - g1_n * (g1_n + 1) / 2.
COMPUTE mu = g1_n * g2_n / 2.
COMPUTE sigma = SQRT(g1_n * g2_n / 12 * ((n + 1) - ties / (n * (n - 1)))).
COMPUTE rank_biserial = 1 - 2 * u / (g1_n * g2_n).
DO IF (sigma > 0).
COMPUTE p = MIN(1, 2 * CDF.NORMAL(-(MAX(u, g1_n * g2_n - u) - mu - 0.5) / sigma, 0, 1)).
COMPUTE r = ABS(u - mu) / sigma / SQRT(n).
ELSE.
COMPUTE p = 1.
END IF.
END IF.
COMPUTE one = 1.
AGGREGATE OUTFILE=* MODE=ADDVARIABLES /BREAK=one /m=N(p).
EXECUTE.
SORT CASES BY p.
DO IF ($CASENUM = 1).
COMPUTE k = 0.
COMPUTE pmax = 0.
ELSE.
COMPUTE k = LAG(k).
COMPUTE pmax = LAG(pmax).
END IF.
DO IF NOT MISSING(p).
COMPUTE k = k + 1.
COMPUTE pmax = MAX(pmax, (m - k + 1) * p).
COMPUTE p_holm = MIN(1, pmax).
END IF.
SORT CASES BY pole_i.
STRING trait (A20) /pole (A2) /g1 g2 (A20).
IF (trait_i = 1) trait = 'extraversion'.
IF (trait_i = 2) trait = 'agreeableness'.
IF (trait_i = 3) trait = 'conscientiousness'.
COMPUTE pole = SUBSTR('HELEHALAHCLC', 2 * pole_i - 1, 2).
COMPUTE g1 = 'not_speaking'.
COMPUTE g2 = 'speaking'.
SAVE TRANSLATE /OUTFILE='sps_table3_conditions.csv' /TYPE=CSV /REPLACE /FIELDNAMES
  /KEEP=trait pole g1 g2 g1_mean g1_median g1_sd g1_n g2_mean g2_median g2_sd g2_n
  u p r rank_biserial p_holm.

* ---- Table 4: per pole and condition, one-way ANOVA of its trait across the combinations.
DATASET ACTIVATE long.
DATASET COPY t4.
DATASET ACTIVATE t4.
SELECT IF (dv_i = trait_i).
COMPUTE pole_i = 1 + (pole = 'LE') + 2 * (pole = 'HA') + 3 * (pole = 'LA') + 4 * (pole = 'HC') + 5 * (pole = 'LC').
SORT CASES BY pole_i cond_order condition combo.
AGGREGATE OUTFILE=* MODE=ADDVARIABLES /BREAK=pole_i cond_order condition combo /gm=MEAN(y) /gn=N.
EXECUTE.
SORT CASES BY pole_i cond_order condition.
AGGREGATE OUTFILE=* MODE=ADDVARIABLES /BREAK=pole_i cond_order condition /grand=MEAN(y).
EXECUTE.
COMPUTE ssw_i = (y - gm) ** 2.
COMPUTE ssb_i = (gm - grand) ** 2.
COMPUTE share = 1 / gn.
AGGREGATE OUTFILE=* /BREAK=pole_i cond_order condition /ssw=SUM(ssw_i) /ssb=SUM(ssb_i)
  /groups=SUM(share) /n=N.
COMPUTE groups = RND(groups).
DO IF (groups >= 2 AND n > groups).
COMPUTE df_between = groups - 1.
COMPUTE df_within = n - groups.
COMPUTE f = (ssb / df_between) / (ssw / df_within).
COMPUTE p = SIG.F(f, df_between, df_within).
COMPUTE eta_sq = ssb / (ssb + ssw).
END IF.
STRING pole (A2).
COMPUTE pole = SUBSTR('HELEHALAHCLC', 2 * pole_i - 1, 2).
SAVE TRANSLATE /OUTFILE='sps_table4_anova.csv' /TYPE=CSV /REPLACE /FIELDNAMES
  /KEEP=pole condition f df_between df_within p eta_sq.
ERASE FILE='sps_long.sav'.
