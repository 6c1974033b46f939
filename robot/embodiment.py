"""PyBulletEmbodiment: cognition's Embodiment protocol on a simulated Jaco2.

One PyBullet client per process, created in setup() and used only from the thread that created
it (PyBullet clients are not thread-safe; separate processes scale, threads do not). Everything
is loaded once and reset with saveState/restoreState, because removeBody leaks. The arm is driven
kinematically along planned trajectories (the plan *is* the motion, so its limits are the arm's
limits) while blocks are simulated; a grasped block hangs from a fixed constraint.
"""

from __future__ import annotations

import dataclasses
import math
import random
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import pybullet as p
from numpy.typing import NDArray

from cognition.actions import Action
from cognition.embodiment import BoardObservation, Cell, Colour, MotionResult
from cognition.parameters import BehaviourParameters
from cognition.perception.board import BoardCalibration, perceive_board
from robot import jaco2, kinematics, motion, urdf
from robot.camera import Lighting, OverheadCamera, board_camera, calibrate, render
from robot.gestures import (
    GESTURES,
    SAFE_POSITION,
    Grip,
    Hold,
    Program,
    Reach,
    ReachJoints,
    gesture_program,
)
from robot.motion import JointTrajectory, Waypoint
from robot.path import PathRecorder
from robot.scene import SceneBodies, SceneLayout, build_scene

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]
Pose = tuple[Vec3, Quat]
#: on_frame(joint_positions, block_poses): 6 arm + 3 finger angles (JOINT_ORDER), and every block
#: (names "R0".."R5", "B0".."B5") plus "hand" (the human's hand) as (position, quaternion xyzw).
FrameCallback = Callable[[tuple[float, ...], Mapping[str, Pose]], None]
JOINT_ORDER: tuple[str, ...] = jaco2.ARM_JOINTS + jaco2.FINGER_JOINTS


class AdvancingClock(Protocol):
    """A simulated clock (cognition.clock.SimClock) the body moves forward by its motions."""

    def advance(self, seconds: float) -> None:
        """Move time forward."""
        ...

ERR_NOT_SETUP = "PyBulletEmbodiment.setup() must be called before using the simulation"
ERR_THREAD = "a PyBullet client must only be used by the thread that created it"
ERR_NO_CELL = "action {action_id!r} needs a target cell"
ERR_BAD_CELL = "cell {cell!r} is not a board cell"
ERR_CELL_BUSY = "cell {cell} is occupied"
ERR_STOCK_EMPTY = "no {colour} block left in the stock"
ERR_NOTHING_TO_CORRECT = "no block in cell {cell} to correct"
ERR_NOT_MOTION = "action {action_id!r} has no motion: nothing to execute"
ERR_PHYSICS_HZ = "physics_hz must divide {base:g} Hz into whole trajectory samples (got {hz!r})"

GRASP_OFFSET = 0.033  # end effector above a block's centre so the finger pads meet its middle
DROP_GAP = 0.003  # release a block this far above the surface: it settles, never penetrates
MISALIGN_RANGE = (0.024, 0.030)  # pick_place_wrong: how far off-centre a misaligned block lands
FINGER_SPEED = 2.5  # rad/s at the 100 % velocity level (open↔closed in 0.4 s)
HUMAN_SPEED = 0.35  # m/s of the human's hand
RELEASE_SETTLE_S = 0.25
SAMPLE_HZ = 1.0 / motion.DT  # trajectories are planned (and by default simulated) at this rate
#: a block hanging from the grasp constraint is stepped at least this often in a coarse mode:
#: at 30 Hz the constraint lags the hand and blocks land up to ~1 cm off; at 120 Hz < 0.5 mm
CARRY_MIN_HZ = 120.0
#: ... and when no block is held or moving (the arm cannot touch them: it does not collide), a
#: coarse mode steps at most this often: nothing in the world can change but the puppet arm
IDLE_HZ = 10.0
REST_SPEED = 1e-3  # m/s and rad/s: a block slower than this is at rest
_ZERO6 = np.zeros(6)


@dataclass(frozen=True)
class TrajectorySample:
    """One recorded end-effector position (simulated time, metres, the action running)."""

    t: float
    x: float
    y: float
    z: float
    action: str


@dataclass
class _Game:
    """What the body knows it did (perception, not this, is the truth about the board)."""

    next_stock: dict[str, int] = field(default_factory=lambda: {"R": 0, "B": 0})
    on_board: dict[int, str] = field(default_factory=dict)


class PyBulletEmbodiment:
    """The simulated Jaco2 at the game table.

    Args:
        layout: table geometry (default SceneLayout()).
        camera / lighting: the overhead camera used by observe_board().
        on_frame: called every 1/frame_hz simulated seconds with (joint_positions, block_poses),
            e.g. to stream the scene to a live viewer.
        frame_hz: rate of on_frame in simulated time (≥ 30 for a smooth viewer).
        realtime: pace the simulation to the wall clock (for live participants); False runs as
            fast as possible (tests, bench, headless games).
        seed: seed used by setup(); reset(seed) reseeds.
        clock: headless games only: a SimClock advanced by every motion's simulated duration,
            so the Dispatcher's event times follow the simulation (live sessions use wall time).
        physics_hz: physics rate. The default (240 Hz) steps once per trajectory sample; a
            divisor such as 30 Hz (pilots) plays the *same* planned trajectories but steps the
            physics every 240/physics_hz samples with a matching time step (a move's last,
            shorter chunk gets its own step), so durations, waypoints and where blocks land
            stay the same while the recorded trajectory is coarser. While a block is held the
            physics runs at ≥ CARRY_MIN_HZ; while only the arm or the (collision-free) hand
            moves and every block rests, at IDLE_HZ; a block just let go settles at physics_hz.
        memo_board: observe_board() re-runs the camera only when the scene differs from the
            last observed one (arm joints, fingers, every block and the hand bit-identical
            ⇒ the same image, so the same perception). For headless pilots; off by default
            because a tool may change the scene behind the embodiment's back.
    """

    def __init__(self, *, layout: SceneLayout | None = None,
                 camera: OverheadCamera | None = None, lighting: Lighting | None = None,
                 on_frame: FrameCallback | None = None, frame_hz: float = 60.0,
                 realtime: bool = False, seed: int = 0,
                 clock: AdvancingClock | None = None, physics_hz: float = SAMPLE_HZ,
                 memo_board: bool = False) -> None:
        stride = SAMPLE_HZ / physics_hz if physics_hz > 0 else 0.0
        if stride < 1 - 1e-9 or abs(stride - round(stride)) > 1e-6:
            raise ValueError(ERR_PHYSICS_HZ.format(base=SAMPLE_HZ, hz=physics_hz))
        self.layout = layout or SceneLayout()
        self.camera = camera or OverheadCamera()
        self.lighting = lighting or Lighting()
        self.on_frame = on_frame
        self.frame_hz = frame_hz
        self.realtime = realtime
        self._seed = seed
        self.clock = clock
        self.step_stride = round(stride)
        self._carry_stride = min(self.step_stride, max(1, round(SAMPLE_HZ / CARRY_MIN_HZ)))
        self._idle_stride = max(self.step_stride, round(SAMPLE_HZ / IDLE_HZ)) if self.step_stride > 1 else 1
        self.memo_board = memo_board
        self._board_memo: tuple[object, BoardObservation] | None = None
        self._samples = 0
        self._dt_set = motion.DT
        #: wall seconds by part (physics, arm_planning, board_perception) since construction,
        #: so a pilot or bench can say where its time goes
        self.timings: dict[str, float] = {"physics": 0.0, "arm_planning": 0.0, "board_perception": 0.0}
        self._client: int | None = None
        self._thread: int | None = None
        self._rng = random.Random(seed)
        self._trajectory: list[TrajectorySample] = []
        #: each perform()'s end-effector path at 20 Hz, returned in its MotionResult
        self._path = PathRecorder()
        self._events: list[tuple[float, str, str]] = []
        self._t = 0.0
        self._steps = 0
        self._wall0 = 0.0
        self._game = _Game()
        self._grasp: int | None = None
        self._held = ""
        self._fingers = jaco2.GRIPPER_OPEN
        self._q = np.array(jaco2.HOME)
        self._ee = kinematics.fk(self._q)[:3, 3]
        #: what board perception renders: the camera's window around the board (fewer pixels, the
        #: same ones); render() still gives the whole frame
        self.board_camera: OverheadCamera = board_camera(self.camera, self.layout,
                                                         BoardCalibration.search_margin)
        self.calibration: BoardCalibration = calibrate(self.board_camera, self.layout)

    # ------------------------------------------------------------------ lifecycle
    def setup(self) -> None:
        """Connect a DIRECT (headless) client, load arm and scene once, snapshot the start state."""
        if self._client is not None:
            return
        self._thread = threading.get_ident()
        c = p.connect(p.DIRECT)
        self._client = c
        p.setGravity(0, 0, -9.81, physicsClientId=c)
        p.setTimeStep(motion.DT, physicsClientId=c)
        p.setPhysicsEngineParameter(deterministicOverlappingPairs=1, numSolverIterations=20,
                                    physicsClientId=c)
        self.bodies: SceneBodies = build_scene(c, self.layout)
        self.arm = p.loadURDF(str(urdf.asset_path()), (0, 0, 0), useFixedBase=True,
                              flags=p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=c)
        names = {p.getJointInfo(self.arm, i, physicsClientId=c)[1].decode(): i
                 for i in range(p.getNumJoints(self.arm, physicsClientId=c))}
        links = {p.getJointInfo(self.arm, i, physicsClientId=c)[12].decode(): i
                 for i in range(p.getNumJoints(self.arm, physicsClientId=c))}
        self._arm_idx = [names[n] for n in jaco2.ARM_JOINTS]
        self._finger_idx = [names[n] for n in jaco2.FINGER_JOINTS]
        self._joint_idx = self._arm_idx + self._finger_idx
        self.ee_link = links[jaco2.END_EFFECTOR]
        for link in range(-1, p.getNumJoints(self.arm, physicsClientId=c)):
            # the arm is a kinematic puppet: it must not shove blocks (grasping is a constraint)
            p.setCollisionFilterGroupMask(self.arm, link, 0, 0, physicsClientId=c)
        p.setJointMotorControlArray(self.arm, self._arm_idx + self._finger_idx, p.VELOCITY_CONTROL,
                                    forces=[0.0] * 9, physicsClientId=c)
        self.ready_q = ready_configuration()
        self._q = self.ready_q.copy()
        self._ee = kinematics.fk(self._q)[:3, 3]
        self._apply(self._q, np.zeros(6))
        for _ in range(120):  # let the stock blocks settle before the snapshot
            p.stepSimulation(physicsClientId=c)
        # the snapshot is taken at 240 Hz in every mode, so every mode starts from the same state
        self._set_dt(motion.DT * self.step_stride)
        self._state = p.saveState(physicsClientId=c)
        self.reset(self._seed)

    def reset(self, seed: int) -> None:
        """Empty board, full stocks, arm at the safe pose, clock and record cleared, rng reseeded."""
        c = self._c()
        if self._grasp is not None:
            p.removeConstraint(self._grasp, physicsClientId=c)
            self._grasp = None
        p.restoreState(stateId=self._state, physicsClientId=c)
        self._rng = random.Random(seed)
        self._trajectory = []
        self._events = []
        self._t = 0.0
        self._steps = 0
        self._samples = 0
        self._board_memo = None
        self._game = _Game()
        self._fingers = jaco2.GRIPPER_OPEN
        self._q = self.ready_q.copy()
        self._ee = kinematics.fk(self._q)[:3, 3]
        self._apply(self._q, np.zeros(6))
        self._wall0 = time.perf_counter()

    def close(self) -> None:
        """Disconnect the client (idempotent)."""
        if self._client is not None:
            p.disconnect(physicsClientId=self._client)
            self._client = None

    # ------------------------------------------------------------------ protocol
    def perform(self, action: Action, params: BehaviourParameters, *, cell: Cell | None = None,
                colour: Colour = "R", correct: Cell | None = None) -> MotionResult:
        """Execute a task action or a gesture; the arm always ends at the safe pose.

        The result carries the end effector's path (20 Hz) for the session record.
        """
        self._begin()
        t0 = self._t
        self._path.start(t0, self._ee)
        result = self._perform(action, params, cell, colour, correct)
        path = self._path.finish()
        if self.clock is not None:
            self.clock.advance(self._t - t0)
        return dataclasses.replace(result, path=path) if self._t > t0 else result

    def _perform(self, action: Action, params: BehaviourParameters, cell: Cell | None,
                 colour: Colour, correct: Cell | None) -> MotionResult:
        t0 = self._t
        try:
            if action.id in ("pick_place_precise", "pick_place_wrong", "replace_human"):
                if cell is None:
                    return MotionResult(False, 0.0, detail=ERR_NO_CELL.format(action_id=action.id))
                if not isinstance(cell, int) or not 0 <= cell < 9:
                    return MotionResult(False, 0.0, detail=ERR_BAD_CELL.format(cell=cell))
                if cell in self._game.on_board and correct != cell:
                    return MotionResult(False, 0.0, detail=ERR_CELL_BUSY.format(cell=cell))
                placed, detail = self._task(action.id, params, cell, colour, correct)
                return MotionResult(placed is not None, self._t - t0, placed, detail)
            if action.id in GESTURES:
                self._run_program(gesture_program(action.id, params, self._rng, self.layout),
                                  params, action.id)
                self._to_safe(params, action.id)
                return MotionResult(True, self._t - t0, detail=action.id)
            return MotionResult(True, 0.0, detail=ERR_NOT_MOTION.format(action_id=action.id))
        except kinematics.IKError as err:
            self._release(action.id)
            self._to_safe(params, action.id)
            return MotionResult(False, self._t - t0, detail=str(err))

    def say(self, sentence: str, params: BehaviourParameters) -> None:
        """The simulation has no loudspeaker: the utterance is logged with its volume."""
        self._events.append((self._t, "say", f"{params.volume or 'mid'}:{sentence}"))

    def play_sound(self, params: BehaviourParameters) -> None:
        """Logged like say(); the participant's browser plays the actual sound."""
        self._events.append((self._t, "sound", params.volume or "mid"))

    def place_human_block(self, cell: Cell) -> None:
        """The human's hand takes a blue block from its stock and puts it in `cell`."""
        self._begin()
        if not isinstance(cell, int) or not 0 <= cell < 9:
            raise ValueError(ERR_BAD_CELL.format(cell=cell))
        if cell in self._game.on_board:
            raise ValueError(ERR_CELL_BUSY.format(cell=cell))
        name = self._take_from_stock("B")
        if name is None:
            raise RuntimeError(ERR_STOCK_EMPTY.format(colour="B"))
        t0 = self._t
        self._human_place(name, cell)
        self._game.on_board[cell] = name
        if self.clock is not None:
            self.clock.advance(self._t - t0)

    def observe_board(self) -> BoardObservation:
        """Render the overhead camera and run the OpenCV pipeline on the image."""
        t0 = time.perf_counter()
        try:
            return self._observe_board()
        finally:
            self.timings["board_perception"] += time.perf_counter() - t0

    def _observe_board(self) -> BoardObservation:
        if not self.memo_board:
            return perceive_board(self.render(self.board_camera), self.calibration)
        key = self._scene_key()
        if self._board_memo is not None and self._board_memo[0] == key:
            return self._board_memo[1]
        board = perceive_board(self.render(self.board_camera), self.calibration)
        self._board_memo = (key, board)
        return board

    def _scene_key(self) -> object:
        """Everything the overhead image depends on that a game can change."""
        return (self.joint_positions, tuple(sorted(self.block_poses().items())), self.camera,
                self.lighting)

    # ------------------------------------------------------------------ extras
    def render(self, camera: OverheadCamera | None = None, lighting: Lighting | None = None
               ) -> NDArray[np.uint8]:
        """The overhead camera image (RGB) of the current scene."""
        return render(self._c(), camera or self.camera, lighting or self.lighting)

    @property
    def client(self) -> int:
        """The PyBullet client id (for tests and tools in this thread)."""
        return self._c()

    @property
    def time_s(self) -> float:
        """Simulated seconds since the last reset."""
        return self._t

    @property
    def trajectory(self) -> tuple[TrajectorySample, ...]:
        """End-effector path of every action since the last reset."""
        return tuple(self._trajectory)

    @property
    def events(self) -> tuple[tuple[float, str, str], ...]:
        """(t, kind, detail) of utterances and sounds since the last reset."""
        return tuple(self._events)

    @property
    def joint_positions(self) -> tuple[float, ...]:
        """Current 6 arm + 3 finger angles, in JOINT_ORDER."""
        return tuple(float(v) for v in self._q) + (self._fingers,) * 3

    def block_poses(self) -> dict[str, Pose]:
        """Every block's pose plus the human hand's ("hand")."""
        c = self._c()
        poses: dict[str, Pose] = {}
        for name, body in self.bodies.blocks.items():
            pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=c)
            poses[name] = (tuple(pos), tuple(orn))  # type: ignore[assignment]
        pos, orn = p.getBasePositionAndOrientation(self.bodies.hand, physicsClientId=c)
        poses["hand"] = (tuple(pos), tuple(orn))  # type: ignore[assignment]
        return poses

    def ee_position(self) -> Vec3:
        """End-effector position as PyBullet computes it (for checks against our FK)."""
        state = p.getLinkState(self.arm, self.ee_link, computeForwardKinematics=True,
                               physicsClientId=self._c())
        return tuple(state[4])  # type: ignore[return-value]

    def set_joints(self, q: Sequence[float]) -> None:
        """Teleport the arm (tests and tools only; actions plan their own motion)."""
        self._q = np.asarray(q, dtype=float)
        self._ee = kinematics.fk(self._q)[:3, 3]
        self._apply(self._q, np.zeros(6))

    # ------------------------------------------------------------------ internals
    def _c(self) -> int:
        if self._client is None:
            raise RuntimeError(ERR_NOT_SETUP)
        if threading.get_ident() != self._thread:
            raise RuntimeError(ERR_THREAD)
        return self._client

    def _begin(self) -> None:
        """Start of an action: re-anchor real-time pacing (time spent thinking is not owed)."""
        self._c()
        self._wall0 = time.perf_counter() - self._t

    def _apply(self, q: NDArray[np.float64], qd: NDArray[np.float64]) -> None:
        """Set all nine joints in one call (per-joint resets cost as much as a physics step)."""
        f = self._fingers
        p.resetJointStatesMultiDof(
            self.arm, self._joint_idx,
            targetValues=[[v] for v in np.asarray(q, dtype=float).tolist()] + [[f], [f], [f]],
            targetVelocities=[[v] for v in np.asarray(qd, dtype=float).tolist()] + [[0.0], [0.0], [0.0]],
            physicsClientId=self._client)

    def _set_dt(self, dt: float) -> None:
        if dt != self._dt_set:
            p.setTimeStep(dt, physicsClientId=self._client)
            self._dt_set = dt

    def _chunks(self, n: int, *, arm_only: bool = False) -> list[int]:
        """The sample indices 1..n a move steps the physics at: every stride-th, and its last.

        `arm_only`: only the arm moves in this move, so a coarse mode may use the idle stride
        if every block is at rest (checked now, at the move's start).
        """
        s = self._carry_stride if self._grasp is not None else self.step_stride
        if arm_only and s > 1 and self._grasp is None and self._blocks_at_rest():
            s = self._idle_stride
        if n < 1:
            return []
        return list(range(1, n + 1)) if s == 1 else [*range(s, n, s), n]

    def _blocks_at_rest(self) -> bool:
        for body in self.bodies.blocks.values():
            lin, ang = p.getBaseVelocity(body, physicsClientId=self._client)
            if max(map(abs, lin)) > REST_SPEED or max(map(abs, ang)) > REST_SPEED:
                return False
        return True

    def _step(self, action: str, ee: NDArray[np.float64] | None = None,
              qd: NDArray[np.float64] | None = None, samples: int = 1) -> None:
        """One simulation step covering `samples` trajectory samples, then the arm is set to its
        commanded state; record and stream.

        Setting the arm after the step keeps the simulated joint states exactly on the plan
        (gravity would otherwise sag the kinematic arm within the step).
        """
        t0 = time.perf_counter()
        dt = motion.DT * samples
        self._set_dt(dt)
        p.stepSimulation(physicsClientId=self._client)
        self._apply(self._q, qd if qd is not None else _ZERO6)
        self._t += dt
        self._steps += 1
        before, self._samples = self._samples, self._samples + samples
        if ee is None:
            ee = self._ee
            self._path.still(self._t, ee)
        self._trajectory.append(TrajectorySample(round(self._t, 6), float(ee[0]), float(ee[1]),
                                                 float(ee[2]), action))
        every = max(1, round(1.0 / (self.frame_hz * motion.DT)))
        if self.on_frame is not None and self._samples // every > before // every:
            self.on_frame(self.joint_positions, self.block_poses())
        self.timings["physics"] += time.perf_counter() - t0
        if self.realtime:
            lag = self._wall0 + self._t - time.perf_counter()
            if lag > 0:
                time.sleep(lag)

    def _play(self, traj: JointTrajectory, action: str) -> None:
        idx = self._chunks(len(traj.q) - 1, arm_only=True) if len(traj.q) > 1 else []
        self._path.move(self._t, traj.dt, traj.q)
        positions = kinematics.fk_positions(traj.q if self.step_stride == 1 else traj.q[[0, *idx]])
        prev = 0
        for i, ee in zip(idx, positions[1:], strict=True):
            self._q = traj.q[i]
            self._step(action, ee, traj.qd[i], i - prev)
            prev = i
        self._ee = positions[-1]

    def _hold(self, seconds: float, action: str, *, settling: bool = False) -> None:
        """Wait; `settling`: a block was just let go, so never at the idle rate."""
        prev = 0
        for k in self._chunks(max(1, round(seconds / motion.DT)), arm_only=not settling):
            self._step(action, samples=k - prev)
            prev = k

    def _grip(self, target: float, params: BehaviourParameters, action: str) -> None:
        """Fingers move with a smooth (minimum-jerk) profile at the personality's speed."""
        scale = motion.limits_for(params).velocity_scale
        start = self._fingers
        duration = max(0.1, abs(target - start) / (FINGER_SPEED * scale))
        n = max(1, round(duration / motion.DT))
        prev = 0
        for k in self._chunks(n, arm_only=True):
            u = k / n
            self._fingers = start + (target - start) * (10 * u**3 - 15 * u**4 + 6 * u**5)
            self._step(action, samples=k - prev)
            prev = k

    def _reach(self, points: Sequence[Waypoint], params: BehaviourParameters, action: str) -> None:
        t0 = time.perf_counter()
        traj, _ = motion.plan_cartesian(self._q, points, params, self._rng)
        self.timings["arm_planning"] += time.perf_counter() - t0
        self._play(traj, action)

    def _to_safe(self, params: BehaviourParameters, action: str) -> None:
        if np.max(np.abs(self._q - self.ready_q)) > 1e-6:
            t0 = time.perf_counter()
            traj = motion.plan_joints(self._q, self.ready_q, params)
            self.timings["arm_planning"] += time.perf_counter() - t0
            self._play(traj, action)
        self._q = self.ready_q.copy()
        if abs(self._fingers - jaco2.GRIPPER_OPEN) > 1e-6:
            self._grip(jaco2.GRIPPER_OPEN, params, action)

    def _run_program(self, program: Program, params: BehaviourParameters, action: str) -> None:
        for step in program:
            if isinstance(step, Reach):
                self._reach(step.points, params, action)
            elif isinstance(step, ReachJoints):
                x, y, _ = step.position
                yaw = step.yaw if step.yaw is not None else motion.yaw_for(x, y)
                t0 = time.perf_counter()
                target = kinematics.ik(kinematics.down_pose(step.position, yaw), self._q)
                traj = motion.plan_joints(self._q, target, params)
                self.timings["arm_planning"] += time.perf_counter() - t0
                self._play(traj, action)
            elif isinstance(step, Grip):
                self._grip(step.fingers, params, action)
            elif isinstance(step, Hold):
                self._hold(step.seconds, action)

    # ------------------------------------------------------------------ blocks
    def _take_from_stock(self, colour: Colour) -> str | None:
        i = self._game.next_stock[colour]
        if i >= len(self.layout.stock(colour)):
            return None
        self._game.next_stock[colour] = i + 1
        return self.layout.block_name(colour, i)

    def _block_pose(self, name: str) -> tuple[Vec3, float]:
        pos, orn = p.getBasePositionAndOrientation(self.bodies.blocks[name],
                                                   physicsClientId=self._client)
        return tuple(pos), p.getEulerFromQuaternion(orn)[2]  # type: ignore[return-value]

    def _task(self, action_id: str, params: BehaviourParameters, cell: Cell, colour: Colour,
              correct: Cell | None) -> tuple[Cell | None, str]:
        """Pick-and-place variants; returns (cell where the block landed, detail)."""
        if action_id == "replace_human":
            colour = "B"
        if correct is not None:
            name = self._game.on_board.pop(correct, None)
            if name is None:
                return None, ERR_NOTHING_TO_CORRECT.format(cell=correct)
        else:
            name = self._take_from_stock(colour)
            if name is None:
                return None, ERR_STOCK_EMPTY.format(colour=colour)
        target, offset, yaw_err = cell, (0.0, 0.0), 0.0
        detail = "corrected" if correct is not None else "precise"
        if action_id == "pick_place_wrong":
            free = [c for c in range(9) if c not in self._game.on_board and c != cell]
            if free and self._rng.random() < 0.5:
                target, detail = self._rng.choice(free), "wrong cell"
            else:
                r = self._rng.uniform(*MISALIGN_RANGE)
                a = self._rng.uniform(0, 2 * math.pi)
                offset, yaw_err, detail = (r * math.cos(a), r * math.sin(a)), \
                    self._rng.uniform(-0.35, 0.35), "misaligned"
        cx, cy, top = self.layout.cell_centre(target)
        place = (cx + offset[0], cy + offset[1], top + self.layout.block_size / 2 + DROP_GAP)
        self._pick_place(name, place, params, action_id, yaw_err)
        self._game.on_board[target] = name
        return target, detail

    def _pick_place(self, name: str, place: Vec3, params: BehaviourParameters, action: str,
                    yaw_error: float = 0.0) -> None:
        """pre-grasp → grasp → post-grasp → pre-release → release → post-release → safe pose."""
        pick, block_yaw = self._block_pose(name)
        pick_yaw = motion.yaw_for(pick[0], pick[1])
        rel = block_yaw - pick_yaw
        # release yaw: the block ends square to the board (plus any deliberate error)
        nominal = motion.yaw_for(place[0], place[1])
        quarter = math.pi / 2
        place_yaw = yaw_error - rel + quarter * round((nominal - (yaw_error - rel)) / quarter)
        to_grasp, to_release = motion.pick_place_waypoints(
            pick, place, params, GRASP_OFFSET, place_yaw)
        to_grasp[-1] = Waypoint("grasp", to_grasp[-1].position, pick_yaw, stop=True)
        if abs(self._fingers - jaco2.GRIPPER_OPEN) > 1e-6:
            self._grip(jaco2.GRIPPER_OPEN, params, action)
        self._reach(to_grasp, params, action)
        self._path.mark("grasp", self._ee)
        self._grip(jaco2.GRIPPER_CLOSED, params, action)
        self._attach(name)
        self._reach(to_release, params, action)
        self._path.mark("release", self._ee)
        self._release(action)
        self._grip(jaco2.GRIPPER_OPEN, params, action)
        self._reach(motion.post_release(place, params, GRASP_OFFSET, place_yaw), params, action)
        self._to_safe(params, action)

    def _attach(self, name: str) -> None:
        """Grasp = a fixed constraint from the end effector to the block, in their current poses."""
        c = self._client
        block = self.bodies.blocks[name]
        ee = p.getLinkState(self.arm, self.ee_link, computeForwardKinematics=True,
                            physicsClientId=c)
        bpos, born = p.getBasePositionAndOrientation(block, physicsClientId=c)
        inv_pos, inv_orn = p.invertTransform(ee[4], ee[5])
        rel_pos, rel_orn = p.multiplyTransforms(inv_pos, inv_orn, bpos, born)
        self._held = name
        self._wake(name)  # a block resting in its stock is asleep: constraints skip sleepers
        self._grasp = p.createConstraint(self.arm, self.ee_link, block, -1, p.JOINT_FIXED,
                                         (0, 0, 0), rel_pos, (0, 0, 0), rel_orn, (0, 0, 0, 1),
                                         physicsClientId=c)
        p.changeConstraint(self._grasp, maxForce=200.0, physicsClientId=c)

    def _release(self, action: str) -> None:
        if self._grasp is None:
            return
        p.removeConstraint(self._grasp, physicsClientId=self._client)
        self._grasp = None
        self._wake(self._held)
        self._hold(RELEASE_SETTLE_S, action, settling=True)

    def _wake(self, name: str) -> None:
        """A block carried slowly may have fallen asleep in the air: wake it so it drops."""
        p.changeDynamics(self.bodies.blocks[name], -1,
                         activationState=p.ACTIVATION_STATE_WAKE_UP, physicsClientId=self._client)

    # ------------------------------------------------------------------ the human
    def _human_place(self, name: str, cell: Cell) -> None:
        """A kinematic hand: reach over the stock, take the block, set it in the cell, withdraw."""
        c = self._client
        hand = self.bodies.hand
        block = self.bodies.blocks[name]
        half = self.layout.block_size / 2
        grip = np.array([0.0, 0.05, -(half + 0.012)])  # block under the fingers
        bpos, _ = p.getBasePositionAndOrientation(block, physicsClientId=c)
        cx, cy, top = self.layout.cell_centre(cell)
        jitter = (self._rng.uniform(-0.002, 0.002), self._rng.uniform(-0.002, 0.002))
        drop = np.array([cx + jitter[0], cy + jitter[1], top + half + DROP_GAP])
        rest = np.array(self.layout.human_rest)
        above = 0.10
        start = np.array(bpos) - grip
        target = drop - grip
        keys: list[tuple[NDArray[np.float64], bool]] = [
            (start + [0, 0, above], False), (start, False), (start + [0, 0, above], True),
            (target + [0, 0, above], True), (target, True), (target + [0, 0, above], False),
            (rest, False)]
        pos = rest.copy()
        yaw_q = p.getQuaternionFromEuler((0, 0, self._rng.uniform(-0.05, 0.05)))
        for goal, carrying in keys:
            n = max(2, round(float(np.linalg.norm(goal - pos)) / HUMAN_SPEED / motion.DT))
            begin = pos
            prev = 0
            for k in self._chunks(n, arm_only=not carrying):  # the hand never collides
                u = k / n
                s = 10 * u**3 - 15 * u**4 + 6 * u**5
                pos = begin + (goal - begin) * s
                p.resetBasePositionAndOrientation(hand, pos.tolist(), (0, 0, 0, 1),
                                                  physicsClientId=c)
                if carrying:
                    p.resetBasePositionAndOrientation(block, (pos + grip).tolist(), yaw_q,
                                                      physicsClientId=c)
                    p.resetBaseVelocity(block, (0, 0, 0), (0, 0, 0), physicsClientId=c)
                self._step("human_place", samples=k - prev)
                prev = k
            if carrying:
                self._wake(name)
            self._hold(0.2, "human_place", settling=carrying)


def ready_configuration() -> NDArray[np.float64]:
    """The safe pose: gripper down above the robot's side, out of the camera's view of the board."""
    x, y, _ = SAFE_POSITION
    return kinematics.ik(kinematics.down_pose(SAFE_POSITION, motion.yaw_for(x, y)), jaco2.HOME)
