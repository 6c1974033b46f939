"""Power of the report's tests for the study's own design, by simulating whole studies.

Why simulation: the report's tests are rank tests inside a counterbalanced, within-participant
design, filtered by exclusions and Holm-corrected over a table; no textbook formula covers that.
So each simulated study has the study's shape (its conditions, its schedule rows, its sessions per
participant, two 1–5 items per trait, a within-participant correlation), its sessions are excluded
at the study's rate exactly as ``sample.analysed`` drops them, and it is analysed by the tests that
build the report (``stats.mann_whitney_rows`` / ``wilcoxon_paired_rows`` / ``holm_rows``, which
the report's ``stats.mann_whitney`` / ``wilcoxon_paired`` / ``holm`` call on one row), grouped as
``tables.table2_poles`` and ``tables.table3_conditions`` group them. ``as_report_input`` turns a
simulated study into the report's input, so a test can check that the report's own tables give
the very p values counted here.

Model of one session's rating of a trait whose pole the robot displayed: a latent perception
``mu + sd_l * (sqrt(r) * b_participant + sqrt(1 - r) * e_session)`` plus independent item noise,
each of the two items rounded to 1–5, the score their mean. ``mu`` and ``sd_l`` are calibrated
per cell (condition × pole) so that the *score* has the cited mean and SD (Gauss–Hermite moments
of the rounded items); ``r`` is the latent correlation of one participant's sessions.
"""

from __future__ import annotations

import tomllib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import optimize
from scipy import stats as sps

from cognition.seeds import derived_seed
from studyapp.data.analysis import stats
from studyapp.data.analysis.poles import (
    POLE_ORDER,
    POLE_THRESHOLD,
    TRAIT_SCORE,
    TRAITS,
    WEIGHT_COLUMN,
    low_high,
    pole_column,
    pole_trait,
)
from studyapp.data.analysis.sample import analysed, in_scope
from studyapp.data.analysis.schema import (
    BFI10_INSTRUMENT,
    BFI10_SCALES,
    SCORE_COLUMNS,
    ReportInput,
    ordered_conditions,
)

PAPER_EFFECTS_FILE = Path(__file__).with_name("paper_effects.toml")
#: Latent correlation of one participant's sessions when the data cannot tell (the paper reports
#: none): 0.38 is the share of participant variance in the synthetic study (0.35² / (0.35² + 0.45²)).
STATED_WITHIN_R = 0.38
#: SD of the noise each item adds to the latent perception (as in the synthetic study).
ITEM_SD = 0.45
DEFAULT_ALPHA = 0.05
DEFAULT_TARGET = 0.80
WILSON_Z = float(sps.norm.isf(0.025))  # 95 % Monte Carlo interval
SIMULATION_CHUNK = 250  # studies analysed at once: bounds memory at large N

NO_DATA = ("no {source} sessions to estimate effects from: {detail}. Run the study (or a pilot "
           "with simulate_study) first, or use --effects paper.")
NONE_COMPLETED = "none has been completed yet"
MISSING_CELL = "condition {condition} has fewer than 2 analysed {pole} sessions"
NO_CONDITIONS = "the study has no conditions with schedule rows"
BAD_PARTICIPANTS = "participants per condition must be whole numbers >= 2, got {value!r}"
BAD_SIMULATIONS = "the number of simulations must be a whole number >= 1, got {value!r}"
BAD_ALPHA = "alpha must lie strictly between 0 and 1, got {value!r}"
BAD_TARGET = "the target power must lie strictly between 0 and 1, got {value!r}"
BAD_WITHIN_R = "the within-participant correlation must lie in [0, 1), got {value!r}"
UNKNOWN_CELL = "the effects give no mean for condition {condition}, pole {pole}"

FAMILY_TABLE2 = "table2"
FAMILY_PAIRED = "table2_paired"
FAMILY_TABLE3 = "table3"
FAMILY_LABELS: Mapping[str, str] = {
    FAMILY_TABLE2: "Table 2, Mann-Whitney U (low vs high pole)",
    FAMILY_PAIRED: "Table 2, paired Wilcoxon (low vs high pole)",
    FAMILY_TABLE3: "Table 3, Mann-Whitney U (first vs second condition)",
}
POWER_COLUMNS: tuple[str, ...] = (
    "family", "test", "trait", "condition", "pole", "participants", "simulations",
    "power", "power_low", "power_high", "power_unadjusted",
)

Weights = tuple[float, float, float]  # (c, e, a) of one session
Progress = Callable[[float, str], None]


class PowerError(ValueError):
    """Power analysis input a researcher has to fix (message says how)."""


@dataclass(frozen=True)
class Cell:
    """Perceived score of the sessions that displayed one pole in one condition."""

    mean: float
    sd: float
    n: int = 0
    cited: str = ""


@dataclass(frozen=True)
class EffectModel:
    """What the simulated studies are drawn from: the cells, r, the exclusion rate."""

    cells: Mapping[tuple[str, str], Cell]
    within_r: float
    exclusion_rate: float
    source: str
    item_sd: float = ITEM_SD


@dataclass(frozen=True)
class PowerDesign:
    """The study's shape: per condition (in report order) its schedule rows, in enrollment order.

    A row is one participant's sessions as (c, e, a) weights. Participant i of a simulated study
    gets row i, so rows must cover the largest sample size asked for.
    """

    rows: Mapping[str, Sequence[Sequence[Weights]]]

    @property
    def conditions(self) -> list[str]:
        return ordered_conditions(pd.Series(list(self.rows)))


@dataclass(frozen=True)
class TestSpec:
    """One test of the report: its family (Holm), label and the groups it compares."""

    family: str
    test: str
    trait: str
    condition: str = ""
    pole: str = ""


@dataclass
class PowerResult:
    """Power per test and sample size, and the smallest sample size reaching the target."""

    table: pd.DataFrame
    smallest_n: dict[str, int | None]
    model: EffectModel
    participants: tuple[int, ...]
    simulations: int
    alpha: float
    target: float
    seed: int
    achieved: dict[str, tuple[float, float]] = field(default_factory=dict)

    def to_json(self) -> dict[str, object]:
        """Plain data for ``--json`` and the job's result file."""
        return {
            "source": self.model.source,
            "within_r": self.model.within_r,
            "exclusion_rate": self.model.exclusion_rate,
            "participants_per_condition": list(self.participants),
            "simulations": self.simulations,
            "alpha": self.alpha,
            "target": self.target,
            "seed": self.seed,
            "tests": self.table.to_dict("records"),
            "smallest_n_table2": self.smallest_n,
        }


def paper_effects(*, within_r: float | None = None) -> EffectModel:
    """The cells of the paper's Table 2 (``paper_effects.toml``), nobody excluded."""
    data = tomllib.loads(PAPER_EFFECTS_FILE.read_text(encoding="utf-8"))
    cells = {
        (c["condition"], c["pole"]): Cell(mean=float(c["mean"]), sd=float(c["sd"]),
                                          n=int(c["n"]), cited=str(c["cited"]))
        for c in data["cell"]
    }
    return EffectModel(cells=cells, within_r=STATED_WITHIN_R if within_r is None else within_r,
                       exclusion_rate=0.0, source=str(data["source"]))


def estimate_effects(data: ReportInput, *, source: str, within_r: float | None = None) -> EffectModel:
    """Cells, r and the exclusion rate of a study's sessions (``data`` holds only those wanted)."""
    scope = in_scope(data)
    if scope.empty:
        raise PowerError(NO_DATA.format(source=source, detail=NONE_COMPLETED))
    sessions = analysed(scope)
    cells: dict[tuple[str, str], Cell] = {}
    for condition in ordered_conditions(sessions["condition"]):
        part = sessions[sessions["condition"] == condition]
        for pole in POLE_ORDER:
            values = part.loc[part[pole_column(pole_trait(pole))] == pole,
                              TRAIT_SCORE[pole_trait(pole)]].dropna()
            if len(values) < 2:
                raise PowerError(NO_DATA.format(source=source, detail=MISSING_CELL.format(
                    condition=condition, pole=pole)))
            cells[(condition, pole)] = Cell(mean=float(values.mean()), sd=float(values.std(ddof=1)),
                                            n=len(values), cited=f"{source} sessions")
    r = _estimated_within_r(sessions, cells) if within_r is None else within_r
    return EffectModel(cells=cells, within_r=r, exclusion_rate=float(scope["excluded"].mean()),
                       source=f"{source} sessions ({len(scope)})")


def _estimated_within_r(sessions: pd.DataFrame, cells: Mapping[tuple[str, str], Cell]) -> float:
    """Correlation of one participant's low- and high-pole ratings of a trait after removing each
    cell's mean, pooled over traits and conditions, lifted to the latent scale (item noise and
    rounding attenuate it); the stated value when too few pairs exist."""
    pairs: list[tuple[float, float]] = []
    for trait in TRAITS:
        low, high = low_high(trait)
        col, dv = pole_column(trait), TRAIT_SCORE[trait]
        for condition, part in sessions.groupby("condition"):
            means = part[part[col].isin((low, high))].groupby(["participant", col])[dv].mean()
            wide = means.unstack(col).reindex(columns=[low, high]).dropna()
            pairs += zip(wide[low] - cells[(str(condition), low)].mean,
                         wide[high] - cells[(str(condition), high)].mean, strict=True)
    if len(pairs) < 4:
        return STATED_WITHIN_R
    a, b = np.asarray(pairs).T
    r_obs = stats.pearson_r(a, b)
    if not np.isfinite(r_obs):
        return STATED_WITHIN_R
    lift = np.mean([c.sd**2 / max(_calibrate(c, ITEM_SD)[1] ** 2, 1e-6) for c in cells.values()])
    return float(np.clip(r_obs * lift, 0.0, 0.95))


def tests_of(conditions: Sequence[str]) -> list[TestSpec]:
    """The report's tests in its row order: Table 2 (and its paired test), Table 3."""
    specs = [TestSpec(family, f"{TRAIT_SCORE[t]}, {c}: {'-'.join(low_high(t))}", t, condition=c)
             for family in (FAMILY_TABLE2, FAMILY_PAIRED) for t in TRAITS for c in conditions]
    if len(conditions) >= 2:
        c1, c2 = conditions[:2]
        specs += [TestSpec(FAMILY_TABLE3, f"{TRAIT_SCORE[pole_trait(p)]}, {p}: {c1}-{c2}",
                           pole_trait(p), pole=p) for p in POLE_ORDER]
    return specs


_NODES, _RAW_WEIGHTS = np.polynomial.hermite_e.hermegauss(48)
_WEIGHTS = _RAW_WEIGHTS / _RAW_WEIGHTS.sum()  # expectation over a standard normal


def _moments(mu: float, sd_l: float, item_sd: float) -> tuple[float, float]:
    """Mean and SD of the mean of two rounded, clipped 1–5 items around a N(mu, sd_l) latent."""
    latent = mu + sd_l * _NODES
    edges = np.array([-np.inf, 1.5, 2.5, 3.5, 4.5, np.inf])
    cdf = sps.norm.cdf((edges[None, :] - latent[:, None]) / max(item_sd, 1e-9))
    prob = np.diff(cdf, axis=1)
    values = np.arange(1, 6)
    m1, m2 = prob @ values, prob @ values**2
    w = _WEIGHTS
    mean = float(w @ m1)
    second = float(w @ ((m2 + m1**2) / 2))
    return mean, float(np.sqrt(max(second - mean**2, 0.0)))


def _calibrate(cell: Cell, item_sd: float) -> tuple[float, float]:
    """Latent (mu, sd) whose rounded two-item score has the cell's mean and SD (closest reachable)."""
    def gap(x: np.ndarray) -> np.ndarray:
        mean, sd = _moments(float(x[0]), float(np.exp(x[1])), item_sd)
        return np.array([mean - cell.mean, sd - cell.sd])

    start = np.array([cell.mean, np.log(max(cell.sd, 0.05))])
    fit = optimize.least_squares(gap, start, bounds=([-2.0, np.log(0.01)], [8.0, np.log(5.0)]))
    return float(fit.x[0]), float(np.exp(fit.x[1]))


def calibration(model: EffectModel) -> dict[tuple[str, str], tuple[float, float]]:
    """Each cell's latent (mu, sd)."""
    return {key: _calibrate(cell, model.item_sd) for key, cell in model.cells.items()}


@dataclass(frozen=True)
class SimulatedStudies:
    """``count`` simulated studies of one size: per condition, item answers and exclusions.

    ``items[condition]`` has shape (studies, participants, sessions, 3 traits in TRAITS order,
    2 items), keyed (reverse-keyed items already flipped back); ``excluded[condition]`` has shape
    (studies, participants, sessions).
    """

    rows: Mapping[str, np.ndarray]  # condition -> (participants, sessions, 3) weights c, e, a
    items: Mapping[str, np.ndarray]
    excluded: Mapping[str, np.ndarray]

    def scores(self, condition: str) -> np.ndarray:
        """(studies, participants, sessions, traits) analysed scores; excluded sessions NaN."""
        score = self.items[condition].mean(axis=-1)
        return np.where(self.excluded[condition][..., None], np.nan, score)


def _weights(design: PowerDesign, condition: str, participants: int) -> np.ndarray:
    rows = design.rows[condition]
    if len(rows) < participants:
        raise PowerError(f"condition {condition} has {len(rows)} schedule rows, {participants} needed")
    lengths = {len(r) for r in rows[:participants]}
    if len(lengths) != 1:
        raise PowerError(f"condition {condition}: schedule rows have different session counts")
    return np.asarray(rows[:participants], dtype=float).reshape(participants, lengths.pop(), 3)


_TRAIT_AXIS = {trait: ("C", "E", "A").index(trait) for trait in TRAITS}  # weight column of a trait


def _poles(weights: np.ndarray, trait: str) -> np.ndarray:
    """The pole each session displayed of ``trait`` (as the report derives it), '' if none."""
    w = weights[..., _TRAIT_AXIS[trait]]
    low, high = low_high(trait)
    return np.select([w >= POLE_THRESHOLD, w <= -POLE_THRESHOLD], [high, low], default="")


def simulate(model: EffectModel, design: PowerDesign, *, participants: int, studies: int,
             rng: np.random.Generator,
             latent: Mapping[tuple[str, str], tuple[float, float]] | None = None) -> SimulatedStudies:
    """Draw ``studies`` whole studies with ``participants`` per condition (``latent``: the
    model's :func:`calibration`, when the caller has it already)."""
    latent = calibration(model) if latent is None else latent
    rows, items, excluded = {}, {}, {}
    r = model.within_r
    for condition in design.conditions:
        w = _weights(design, condition, participants)
        n, k, _ = w.shape
        mu = np.full((n, k, len(TRAITS)), 3.0)
        sd = np.zeros((n, k, len(TRAITS)))
        for j, trait in enumerate(TRAITS):
            pole = _poles(w, trait)
            for value in np.unique(pole[pole != ""]):
                if (condition, str(value)) not in latent:
                    raise PowerError(UNKNOWN_CELL.format(condition=condition, pole=value))
                mu[..., j][pole == value], sd[..., j][pole == value] = latent[(condition, str(value))]
        person = rng.standard_normal((studies, n, 1, len(TRAITS)))
        session = rng.standard_normal((studies, n, k, len(TRAITS)))
        z = np.sqrt(r) * person + np.sqrt(1.0 - r) * session
        noise = rng.normal(0.0, model.item_sd, (studies, n, k, len(TRAITS), 2))
        items[condition] = np.clip(np.rint((mu + sd * z)[..., None] + noise), 1, 5)
        excluded[condition] = rng.random((studies, n, k)) < model.exclusion_rate
        rows[condition] = w
    return SimulatedStudies(rows=rows, items=items, excluded=excluded)


def _group(scores: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(studies, sessions in the group) scores of one trait; mask is (participants, sessions)."""
    return scores[:, mask]


def _participant_means(scores: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(studies, participants) mean rating over each participant's sessions in the group."""
    take = mask[None, :, :] & ~np.isnan(scores)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(take, scores, 0.0).sum(axis=2) / take.sum(axis=2)


def analyse(sim: SimulatedStudies, conditions: Sequence[str]) -> dict[str, np.ndarray]:
    """p and Holm-adjusted p of every test, per family: arrays (studies, tests of the family)."""
    p: dict[str, list[np.ndarray]] = {FAMILY_TABLE2: [], FAMILY_PAIRED: [], FAMILY_TABLE3: []}
    analysed_scores = {c: sim.scores(c) for c in conditions}
    for trait in TRAITS:
        j = TRAITS.index(trait)
        low, high = low_high(trait)
        for condition in conditions:
            scores = analysed_scores[condition][..., j]
            pole = _poles(sim.rows[condition], trait)
            p[FAMILY_TABLE2].append(stats.mann_whitney_rows(
                _group(scores, pole == low), _group(scores, pole == high))["p"])
            p[FAMILY_PAIRED].append(stats.wilcoxon_paired_rows(
                _participant_means(scores, pole == low), _participant_means(scores, pole == high))["p"])
    if len(conditions) >= 2:
        c1, c2 = conditions[:2]
        for pole_name in POLE_ORDER:
            j = TRAITS.index(pole_trait(pole_name))
            groups = [_group(analysed_scores[c][..., j], _poles(sim.rows[c], pole_trait(pole_name)) == pole_name)
                      for c in (c1, c2)]
            p[FAMILY_TABLE3].append(stats.mann_whitney_rows(*groups)["p"])
    out: dict[str, np.ndarray] = {}
    for family, columns in p.items():
        if columns:
            raw = np.column_stack(columns)
            out[family] = raw
            out[f"{family}_holm"] = stats.holm_rows(raw)
    return out


def wilson_interval(successes: np.ndarray, trials: int, z: float = WILSON_Z) -> tuple[np.ndarray, np.ndarray]:
    """Wilson score interval of a binomial proportion (Monte Carlo error of a power estimate)."""
    k = np.asarray(successes, dtype=float)
    phat = k / trials
    centre = (phat + z**2 / (2 * trials)) / (1 + z**2 / trials)
    half = z * np.sqrt(phat * (1 - phat) / trials + z**2 / (4 * trials**2)) / (1 + z**2 / trials)
    return centre - half, centre + half


def parse_participants(text: str) -> list[int]:
    """"24,36,48" -> [24, 36, 48]; anything else is refused with the researcher's words."""
    try:
        values = [int(part) for part in str(text).split(",") if part.strip()]
    except ValueError:
        raise PowerError(BAD_PARTICIPANTS.format(value=text)) from None
    if not values:
        raise PowerError(BAD_PARTICIPANTS.format(value=text))
    return values


def check_inputs(*, participants: Sequence[int], simulations: int, alpha: float, target: float,
                 within_r: float | None = None) -> None:
    """Refuse values a researcher mistyped, before any work, with a message naming them."""
    for n in participants:
        if isinstance(n, bool) or not isinstance(n, int) or n < 2:
            raise PowerError(BAD_PARTICIPANTS.format(value=n))
    if not participants:
        raise PowerError(BAD_PARTICIPANTS.format(value=""))
    if isinstance(simulations, bool) or not isinstance(simulations, int) or simulations < 1:
        raise PowerError(BAD_SIMULATIONS.format(value=simulations))
    if not 0 < alpha < 1:
        raise PowerError(BAD_ALPHA.format(value=alpha))
    if not 0 < target < 1:
        raise PowerError(BAD_TARGET.format(value=target))
    if within_r is not None and not 0 <= within_r < 1:
        raise PowerError(BAD_WITHIN_R.format(value=within_r))


def power_analysis(model: EffectModel, design: PowerDesign, *, participants: Sequence[int],
                   simulations: int, alpha: float = DEFAULT_ALPHA, target: float = DEFAULT_TARGET,
                   seed: int = 0, progress: Progress | None = None) -> PowerResult:
    """Power of every test of Tables 2–3 (and the paired test) at each sample size, under Holm."""
    check_inputs(participants=participants, simulations=simulations, alpha=alpha, target=target,
                 within_r=model.within_r)
    conditions = design.conditions
    if not conditions:
        raise PowerError(NO_CONDITIONS)
    specs = tests_of(conditions)
    latent = calibration(model)
    rows: list[dict[str, object]] = []
    sizes = tuple(sorted(set(participants)))
    for step, n in enumerate(sizes):
        rng = np.random.default_rng(derived_seed(seed, "power", n))
        hits: dict[str, np.ndarray] = {}
        for start in range(0, simulations, SIMULATION_CHUNK):
            count = min(SIMULATION_CHUNK, simulations - start)
            sim = simulate(model, design, participants=n, studies=count, rng=rng, latent=latent)
            for key, p in analyse(sim, conditions).items():
                hits[key] = hits.get(key, 0) + np.sum(p < alpha, axis=0)  # NaN p: not significant
            if progress:
                progress((step + (start + count) / simulations) / len(sizes),
                         f"{n} per condition: {start + count}/{simulations} studies")
        index = {family: 0 for family in FAMILY_LABELS}
        for spec in specs:
            i = index[spec.family]
            index[spec.family] += 1
            k = hits[f"{spec.family}_holm"][i]
            low, high = wilson_interval(np.array(k), simulations)
            rows.append({"family": spec.family, "test": spec.test, "trait": TRAIT_SCORE[spec.trait],
                         "condition": spec.condition, "pole": spec.pole, "participants": n,
                         "simulations": simulations, "power": k / simulations,
                         "power_low": float(low), "power_high": float(high),
                         "power_unadjusted": hits[spec.family][i] / simulations})
    table = pd.DataFrame(rows, columns=list(POWER_COLUMNS))
    return PowerResult(table=table, smallest_n=smallest_n(table, target), model=model,
                       participants=sizes, simulations=simulations, alpha=alpha, target=target,
                       seed=seed)


def smallest_n(table: pd.DataFrame, target: float) -> dict[str, int | None]:
    """Per Table 2 test, the smallest simulated size whose power reaches the target (None: none)."""
    out: dict[str, int | None] = {}
    for family in (FAMILY_TABLE2, FAMILY_PAIRED):
        part = table[table["family"] == family]
        for test, rows in part.groupby("test", sort=False):
            reached = rows.loc[rows["power"] >= target, "participants"]
            out[f"{family}: {test}"] = int(reached.min()) if len(reached) else None
    return out


def as_report_input(sim: SimulatedStudies, study: int, *, name: str = "power") -> ReportInput:
    """Simulated study number ``study`` as the report's input (the two other BFI scales at 3)."""
    scores_rows: list[dict[str, object]] = []
    responses: list[dict[str, object]] = []
    person = 0
    for condition, weights in sim.rows.items():
        items = sim.items[condition][study]
        excluded = sim.excluded[condition][study]
        for p in range(weights.shape[0]):
            person += 1
            code = f"S{person:03d}"
            for s in range(weights.shape[1]):
                keyed = {scale: (3.0, 3.0) for scale in SCORE_COLUMNS}
                for j, trait in enumerate(TRAITS):
                    keyed[TRAIT_SCORE[trait]] = tuple(items[p, s, j])
                w = dict(zip(("c", "e", "a"), weights[p, s], strict=True))
                scores_rows.append({
                    "participant": code, "condition": condition, "session_index": s + 1,
                    "personality": "", **{WEIGHT_COLUMN[t.upper()]: w[t] for t in "cea"},
                    "pilot": False, "attention_ok": not excluded[p, s],
                    "excluded": bool(excluded[p, s]),
                    "exclusion_reason": "attention_check" if excluded[p, s] else "",
                    **{scale: float(np.mean(v)) for scale, v in keyed.items()},
                    "open_text": "", "speed_flag": False,
                })
                for scale, spec in BFI10_SCALES.items():
                    for (item, reverse), value in zip(spec, keyed[scale], strict=True):
                        responses.append({"participant": code, "session_index": s + 1,
                                          "instrument": BFI10_INSTRUMENT, "item": item,
                                          "position": len(responses) % 11 + 1,
                                          "value": int(6 - value) if reverse else int(value)})
    return ReportInput(scores_wide=pd.DataFrame(scores_rows), responses_long=pd.DataFrame(responses),
                       study=name)
