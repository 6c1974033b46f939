"""How the mind meets a body: the Embodiment and HumanPlayer protocols and board types.

cognition never knows whether it drives a PyBullet arm, a text board or a real Jaco2: the
Dispatcher talks to these protocols only. Perception (`observe_board`) is the source of truth
for the board; the Dispatcher compares it with what it expected and corrects misplacements.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal, Protocol

if TYPE_CHECKING:
    from cognition.actions import Action
    from cognition.parameters import BehaviourParameters

#: 0..8, row-major; row 0 is the far side from the human (robot side); 4 is the centre.
Cell = int
#: Robot blocks are red, human blocks blue.
Colour = Literal["R", "B"]
ROBOT: Colour = "R"
HUMAN: Colour = "B"
N_CELLS = 9

ERR_CELLS_LEN = "a board observation needs exactly 9 cells, got {n}"
ERR_CELL_VALUE = "cell {i} holds {value!r}: must be 'R', 'B' or None"
ERR_MISALIGNED = "misaligned cell {cell!r} must be an occupied cell in 0..8"


@dataclass(frozen=True)
class BoardObservation:
    """What perception sees on the board: colours per cell and off-centre blocks."""

    cells: tuple[Colour | None, ...]
    misaligned: tuple[Cell, ...] = ()

    def __post_init__(self) -> None:
        cells = tuple(self.cells)
        if len(cells) != N_CELLS:
            raise ValueError(ERR_CELLS_LEN.format(n=len(cells)))
        for i, value in enumerate(cells):
            if value not in ("R", "B", None):
                raise ValueError(ERR_CELL_VALUE.format(i=i, value=value))
        misaligned = tuple(self.misaligned)
        for cell in misaligned:
            if not isinstance(cell, int) or not 0 <= cell < N_CELLS or cells[cell] is None:
                raise ValueError(ERR_MISALIGNED.format(cell=cell))
        object.__setattr__(self, "cells", cells)
        object.__setattr__(self, "misaligned", misaligned)

    def as_text(self) -> str:
        """Rows separated by '/', '.' for empty: "RBR/B.B/..."."""
        chars = [c or "." for c in self.cells]
        return "/".join("".join(chars[r * 3:r * 3 + 3]) for r in range(3))

    @classmethod
    def empty(cls) -> BoardObservation:
        """An empty board, as at the start of a game."""
        return cls(cells=(None,) * N_CELLS)


@dataclass(frozen=True)
class MotionPath:
    """The end effector's path during one action, sampled at a fixed rate (the manipulation check).

    `points[k]` is the (x, y, z) position in metres at `k / hz` seconds after the action began;
    `marks` names moments of the action ("grasp", "release") as (index of the first point at or
    after it, x, y, z). A body that has no arm (the text board) records none.
    """

    hz: float
    points: tuple[tuple[float, float, float], ...]
    marks: dict[str, tuple[int, float, float, float]] = field(default_factory=dict)


@dataclass(frozen=True)
class MotionResult:
    """Outcome of one embodied action; `placed_cell` is where a block actually landed."""

    ok: bool
    duration_s: float
    placed_cell: Cell | None = None
    detail: str = ""
    path: MotionPath | None = None


class Embodiment(Protocol):
    """A body the Dispatcher can act through. Constructors do no I/O: heavy work in setup()."""

    def setup(self) -> None:
        """Load assets/models, connect; called once before the first action."""
        ...

    def perform(
        self,
        action: Action,
        params: BehaviourParameters,
        *,
        cell: Cell | None = None,
        colour: Colour = "R",
        correct: Cell | None = None,
    ) -> MotionResult:
        """Execute a motion/task action.

        Task actions pick a block of `colour` from its stock and place it at `cell`;
        pick_place_wrong lands misaligned in `cell` or in a wrong free cell; replace_human uses
        colour "B". To fix a misplaced block: pick_place_precise with correct=<cell holding it>
        moves it to `cell` (or re-centres it when correct == cell). Gestures are any non-verbal
        motion action of the catalogue; `wait` just waits.
        """
        ...

    def say(self, sentence: str, params: BehaviourParameters) -> None:
        """Utter a sentence (volume / language style already chosen)."""
        ...

    def play_sound(self, params: BehaviourParameters) -> None:
        """The Not-Speaking turn notification (a wave sound)."""
        ...

    def place_human_block(self, cell: Cell) -> None:
        """Animate the human's hand putting a blue block at `cell` (see HumanPlayer)."""
        ...

    def observe_board(self) -> BoardObservation:
        """Perceive the board (robot: camera image -> OpenCV pipeline)."""
        ...

    def reset(self, seed: int) -> None:
        """Empty board, arm home, reseed any noise."""
        ...

    def close(self) -> None:
        """Release resources."""
        ...


class HumanPlayer(Protocol):
    """Where the human's moves come from: a participant's click, a bot or a simulated user.

    In live sessions the participant clicks a cell and the robot side puts the blue block in the
    simulation (the Dispatcher calls `Embodiment.place_human_block` when
    `animates_human` is True); with a physical board the human places it and perception sees
    it, so the Dispatcher only observes.
    """

    def wait_move(self, board: BoardObservation) -> Cell:
        """Block until the human chooses a cell; return it (may be wrong: the game validates)."""
        ...
