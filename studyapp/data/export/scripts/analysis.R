# PersonaLab: the report's Tables 2-5 from this export folder alone, in base R.
#
#   Rscript analysis.R [EXPORT_DIR] [OUT_DIR] [--include-pilot] [--include-dropouts]
#
# Reads scores_wide.csv (one row per session), keeps the sessions the report analyses (excluded
# sessions dropped; pilot sessions dropped unless --include-pilot; sessions of participants who
# dropped out dropped unless --include-dropouts, as the report analyses completers) and writes
# table2_poles.csv, table3_conditions.csv, table4_anova.csv and table5_cross.csv into OUT_DIR
# (default EXPORT_DIR/R_tables) with the report's columns, so the two can be compared cell by cell.
# Conventions, as the report's (codebook.csv and the report's glossary say the same):
#  * poles come from the weights: w >= 1/3 is the high pole, w <= -1/3 the low pole;
#  * wilcox.test's defaults: exact p without ties and with n < 50, else the normal
#    approximation with tie and continuity correction; u is W of wilcox.test(g1, g2);
#  * r = |Z| / sqrt(n1 + n2), Z tie-corrected without continuity correction;
#    rank_biserial = 1 - 2 U / (n1 n2), > 0 when G2 tends to be higher;
#  * the paired test: each participant's mean rating under the low and under the high pole,
#    wilcox.test(high, low, paired = TRUE); V, and the matched-pairs rank-biserial;
#  * Holm (p.adjust(method = "holm")) over all rows of a table;
#  * Table 4: one-way aov of the trait across the combinations with the other traits' poles.

args <- commandArgs(trailingOnly = TRUE)
include_pilot <- "--include-pilot" %in% args
include_dropouts <- "--include-dropouts" %in% args
args <- args[!(args %in% c("--include-pilot", "--include-dropouts"))]
export_dir <- if (length(args) >= 1) args[1] else "."
out_dir <- if (length(args) >= 2) args[2] else file.path(export_dir, "R_tables")
dir.create(out_dir, showWarnings = FALSE, recursive = TRUE)

TRAITS <- c("E", "A", "C")
TRAIT_SCORE <- c(E = "extraversion", A = "agreeableness", C = "conscientiousness")
WEIGHT <- c(C = "w_c", E = "w_e", A = "w_a")
SCORES <- c("extraversion", "agreeableness", "conscientiousness", "emotional_stability", "openness")
POLE_ORDER <- c("HE", "LE", "HA", "LA", "HC", "LC")
KNOWN_CONDITIONS <- c("not_speaking", "speaking")

truthy <- function(x) tolower(trimws(as.character(x))) %in% c("true", "1", "1.0", "yes", "y", "t")

scores <- read.csv(file.path(export_dir, "scores_wide.csv"), stringsAsFactors = FALSE,
                   colClasses = c(participant = "character", condition = "character"),
                   na.strings = "")
scores <- scores[!truthy(scores$excluded), , drop = FALSE]
if (!include_pilot) scores <- scores[!truthy(scores$pilot), , drop = FALSE]
if (!include_dropouts && "dropped_out" %in% names(scores)) {
  scores <- scores[!truthy(scores$dropped_out), , drop = FALSE]
}
for (s in SCORES) scores[[s]] <- suppressWarnings(as.numeric(scores[[s]]))
for (t in names(WEIGHT)) {
  w <- as.numeric(scores[[WEIGHT[[t]]]])
  scores[[paste0("pole_", t)]] <- ifelse(w >= 1 / 3, paste0("H", t), ifelse(w <= -1 / 3, paste0("L", t), ""))
}
for (t in TRAITS) {
  others <- setdiff(c("C", "E", "A"), t)
  combo <- paste(scores[[paste0("pole_", others[1])]], scores[[paste0("pole_", others[2])]], sep = "+")
  combo <- gsub("^\\++|\\++$", "", combo)
  scores[[paste0("combo_", t)]] <- ifelse(combo == "", "neutral", combo)
}
present <- unique(scores$condition)
conditions <- c(KNOWN_CONDITIONS[KNOWN_CONDITIONS %in% present],
                sort(setdiff(present, KNOWN_CONDITIONS), method = "radix"))

describe <- function(x, prefix) {
  x <- x[!is.na(x)]
  n <- length(x)
  out <- list(if (n) mean(x) else NA, if (n) median(x) else NA, if (n > 1) sd(x) else NA, n)
  names(out) <- paste0(prefix, c("_mean", "_median", "_sd", "_n"))
  out
}

mann_whitney <- function(x, y) {
  x <- x[!is.na(x)]; y <- y[!is.na(y)]
  n1 <- length(x); n2 <- length(y)
  if (n1 == 0 || n2 == 0) return(list(u = NA, p = NA, r = NA, rank_biserial = NA))
  test <- suppressWarnings(wilcox.test(x, y))
  u <- unname(test$statistic)
  n <- n1 + n2
  ties <- table(c(x, y))
  sigma <- sqrt(n1 * n2 / 12 * ((n + 1) - sum(ties^3 - ties) / (n * (n - 1))))
  p <- if (sigma == 0) 1 else test$p.value  # every value tied: no evidence either way
  list(u = u, p = p, r = abs(u - n1 * n2 / 2) / sigma / sqrt(n), rank_biserial = 1 - 2 * u / (n1 * n2))
}

wilcoxon_paired <- function(low, high) {
  keep <- !(is.na(low) | is.na(high))
  low <- low[keep]; high <- high[keep]
  out <- list(wilcoxon_w = NA, wilcoxon_p = NA, wilcoxon_n = length(low), wilcoxon_rbc = NA)
  d <- high - low
  d <- d[d != 0]
  if (length(d) == 0) return(out)
  test <- suppressWarnings(wilcox.test(high, low, paired = TRUE))
  ranks <- rank(abs(d))
  out$wilcoxon_w <- unname(test$statistic)
  out$wilcoxon_p <- test$p.value
  out$wilcoxon_rbc <- (sum(ranks[d > 0]) - sum(ranks[d < 0])) / sum(ranks)
  out
}

participant_means <- function(part, pole_col, pole, dv) {
  sub <- part[part[[pole_col]] == pole & !is.na(part[[dv]]), , drop = FALSE]
  if (nrow(sub) == 0) return(setNames(numeric(0), character(0)))
  m <- tapply(sub[[dv]], sub$participant, mean)
  setNames(as.numeric(m), names(m))
}

compare <- function(g1, g2) c(describe(g1, "g1"), describe(g2, "g2"), mann_whitney(g1, g2))

finish <- function(rows, paired = TRUE) {
  table <- do.call(rbind, lapply(rows, function(r) as.data.frame(r, stringsAsFactors = FALSE)))
  if (is.null(table)) return(NULL)
  table$p_holm <- p.adjust(table$p, method = "holm")
  if (paired) table$wilcoxon_p_holm <- p.adjust(table$wilcoxon_p, method = "holm")
  cols <- names(table)
  at <- match("rank_biserial", cols)
  table[, c(cols[1:at], "p_holm", setdiff(cols[-(1:at)], "p_holm"))]  # the report's column order
}

pole_rows <- function(cross) {
  rows <- list()
  for (t in TRAITS) {
    own <- TRAIT_SCORE[[t]]
    dvs <- if (cross) setdiff(SCORES, own) else own
    low <- paste0("L", t); high <- paste0("H", t); col <- paste0("pole_", t)
    for (condition in conditions) {
      part <- scores[scores$condition == condition, , drop = FALSE]
      for (dv in dvs) {
        lows <- participant_means(part, col, low, dv)
        highs <- participant_means(part, col, high, dv)
        people <- union(names(lows), names(highs))
        head <- list(trait = own)
        if (cross) head$dependent <- dv
        head <- c(head, list(condition = condition, g1 = low, g2 = high))
        rows[[length(rows) + 1]] <- c(
          head,
          compare(part[part[[col]] == low, dv], part[part[[col]] == high, dv]),
          wilcoxon_paired(unname(lows[people]), unname(highs[people]))
        )
      }
    }
  }
  finish(rows)
}

conditions_rows <- function() {
  if (length(conditions) < 2) return(NULL)
  rows <- list()
  for (pole in POLE_ORDER) {
    t <- substr(pole, 2, 2); dv <- TRAIT_SCORE[[t]]
    part <- scores[scores[[paste0("pole_", t)]] == pole, , drop = FALSE]
    rows[[length(rows) + 1]] <- c(
      list(trait = dv, pole = pole, g1 = conditions[1], g2 = conditions[2]),
      compare(part[part$condition == conditions[1], dv], part[part$condition == conditions[2], dv])
    )
  }
  finish(rows, paired = FALSE)
}

anova_rows <- function() {
  rows <- list()
  for (pole in POLE_ORDER) {
    t <- substr(pole, 2, 2); dv <- TRAIT_SCORE[[t]]; combo <- paste0("combo_", t)
    for (condition in conditions) {
      part <- scores[scores$condition == condition & scores[[paste0("pole_", t)]] == pole, , drop = FALSE]
      data <- part[!is.na(part[[dv]]), c(dv, combo), drop = FALSE]
      groups <- length(unique(data[[combo]]))
      res <- list(f = NA, df_between = NA, df_within = NA, p = NA, eta_sq = NA)
      if (groups >= 2 && nrow(data) > groups) {
        fit <- summary(aov(data[[dv]] ~ factor(data[[combo]])))[[1]]
        res <- list(f = fit[1, "F value"], df_between = fit[1, "Df"], df_within = fit[2, "Df"],
                    p = fit[1, "Pr(>F)"], eta_sq = fit[1, "Sum Sq"] / sum(fit[, "Sum Sq"]))
        if (fit[2, "Sum Sq"] <= 1e-12 * sum(fit[, "Sum Sq"])) {  # no spread within the groups
          res$f <- Inf; res$p <- 0; res$eta_sq <- 1
        }
      }
      rows[[length(rows) + 1]] <- c(list(pole = pole, condition = condition), res)
    }
  }
  do.call(rbind, lapply(rows, function(r) as.data.frame(r, stringsAsFactors = FALSE)))
}

write_table <- function(table, name) {
  if (is.null(table)) return(invisible(NULL))
  path <- file.path(out_dir, name)
  write.csv(table, path, row.names = FALSE, na = "")
  cat(path, "\n")
}

write_table(pole_rows(cross = FALSE), "table2_poles.csv")
write_table(conditions_rows(), "table3_conditions.csv")
write_table(anova_rows(), "table4_anova.csv")
write_table(pole_rows(cross = TRUE), "table5_cross.csv")
