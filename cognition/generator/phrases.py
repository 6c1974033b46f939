"""Action descriptions for the synthetic data set: catalogue phrases plus paraphrase families.

The model only has to read from the action text which parameters apply (speech, sound,
motion, none), but it must do so for wordings it never saw: the issue's claim is that the
generator works for "any action described in words". So each family mixes hand-written
paraphrases of the catalogue actions with template combinations, and whole phrases are held out.
"""

from __future__ import annotations

import itertools
import random
from dataclasses import dataclass

from cognition.actions import CATALOGUE
from cognition.generator.mapping import Modality
from cognition.generator.modality import action_modalities, normalise
from cognition.generator.phrases_it import HAND_IT, templates_it

Family = str  # "pick_place", "gesture", "utterance", "sound", "idle"


@dataclass(frozen=True)
class Phrase:
    """One action description with the modalities it implies and the family it came from."""

    text: str
    family: Family
    modalities: frozenset[Modality]
    catalogue: bool = False


_MOTION: frozenset[Modality] = frozenset({"motion"})
_SPEECH: frozenset[Modality] = frozenset({"speech"})
_SOUND: frozenset[Modality] = frozenset({"sound"})
_NONE: frozenset[Modality] = frozenset()

FAMILY_MODALITIES: dict[Family, frozenset[Modality]] = {
    "pick_place": _MOTION,
    "gesture": _MOTION,
    "utterance": _SPEECH,
    "sound": _SOUND,
    "idle": _NONE,
}

# --- hand-written paraphrases ------------------------------------------------------------------

_HAND: dict[Family, tuple[str, ...]] = {
    "pick_place": (
        "pick up a block and put it exactly in the middle of the cell",
        "grab a red block and place it neatly on the target square",
        "carefully take a piece and set it down precisely where it belongs",
        "pick a block and drop it slightly off the cell",
        "take a block and put it in the wrong square",
        "place the block carelessly so it ends up misaligned",
        "take the human's blue block and place it for them",
        "do the human's move by placing their block yourself",
        "replace the participant and put their piece on the board",
        "move a block from the stock to the board",
        "transfer a lego brick onto the chessboard",
        "lift a block from the pile and lay it on an empty square",
        "fetch a red piece and position it in the free cell",
        "collect the next block and stack it on the board",
        "grasp the block, carry it over the board and release it in the cell",
        "put a block down in the centre of the board",
        "fix the misplaced block by moving it back into its cell",
        "correct the position of the crooked block",
        "pick the block up again and re-place it properly",
        "play your turn by placing a red block",
        "complete the robot's move with a pick and place",
        "take a blue piece from the human's stock and place it",
        "carry the block to the corner cell and let go",
        "pick and place a block on the grid",
    ),
    "gesture": (
        "move the arm widely from left to right",
        "sweep the gripper sideways so everyone can see it",
        "raise the arm up high and bring it down again",
        "bob the gripper up and down in a big motion",
        "pull the arm back towards the base",
        "withdraw the arm away from the human",
        "tuck the gripper behind the arm",
        "hide the hand behind the robot's body",
        "lean the arm towards the person",
        "approach the participant slowly",
        "move forward towards the user",
        "jab the gripper towards the human",
        "thrust the arm forward aggressively",
        "swing the arm sideways in a menacing way",
        "snap the gripper open and shut",
        "open and close the fingers repeatedly to provoke",
        "point the gripper at the board",
        "tap the table next to the board to keep the human on task",
        "gesture towards the board to focus the human's attention",
        "wiggle the wrist aimlessly",
        "wander around with the arm for no reason",
        "make an unpredictable motion with the arm",
        "wave the arm at the human",
        "draw a circle in the air with the gripper",
        "nod with the gripper",
        "shake the arm as if saying no",
        "stretch the arm out towards the human",
        "rotate the wrist back and forth",
        "hover the gripper over the board",
        "bow with the whole arm",
        "greet the human by waving the gripper",
        "wave hello to the user",
        "rap on the board with the gripper",
        "knock the gripper against the table",
        "mime talking with the gripper",
        "beckon the human closer with the arm",
        "signal with the arm that it is the human's turn",
        "point to the human's blocks",
        "poke towards the human's side of the board",
        "clap the gripper fingers together",
        "make a sign with the arm that means stop",
        "salute the participant with the arm",
    ),
    "utterance": (
        "tell the human it's their turn now",
        "inform the participant that they can place a block",
        "say that the human may play now",
        "let the user know the robot played instead of them",
        "explain that the robot has taken the human's turn",
        "say something cheerful and excited",
        "crack a funny joke",
        "ask the participant what they think about the game",
        "ask the user how their day is going",
        "tell an anecdote about yourself",
        "share a story from your past",
        "call out to get the human to listen",
        "ask whether you can be of any use",
        "ask a thoughtful question about the game",
        "say you would rather not chat",
        "say that you prefer to keep quiet",
        "show sympathy for how the human feels",
        "say that you understand how they feel",
        "praise the participant's move",
        "compliment the human on their play",
        "ask the human if they need help",
        "offer your help to the user",
        "say there is no need to be angry",
        "reassure the human that nothing is wrong",
        "disagree with what the human just did",
        "complain about the human's choice",
        "ask a question meant to provoke the human",
        "claim that you are never wrong",
        "argue that your way is the best one",
        "remind the participant to concentrate on the game",
        "give the human advice on the next move",
        "explain the rules of the game again",
        "encourage the human to play fairly",
        "ask an unrelated random question",
        "make a careless comment",
        "mention something that makes no sense",
        "contradict what you said before",
        "greet the participant",
        "thank the human for playing",
        "say goodbye at the end of the game",
        "announce that the board is complete",
        "apologise for the mistake",
        "congratulate the user on a good move",
        "whisper a short remark",
        "state that it is the human's move",
        "talk about the blocks on the board",
        "tell the human to move faster",
        "say wave to the camera",
        "say ding dong",
        "say beep beep",
        "tell the human where the arm will go next",
        "describe the motion you just made",
        "ask the human to raise their arm",
        "comment on how the robot moved",
        "chat about the game",
        "speak up about fairness",
        "say out loud which block you will pick",
    ),
    "sound": (
        "notify the human with a wave sound",
        "play the wave sound to signal the turn",
        "play a short beep",
        "ring a chime to signal the human's turn",
        "emit a notification tone",
        "sound a bell when it is the human's turn",
        "play a jingle for the participant",
        "make a beeping noise",
        "buzz to indicate that the human can play",
        "trigger an audio cue for the user's turn",
        "play a soft ding",
        "emit a short whistle",
        "sound an alarm tone",
        "signal the human's turn with a tone",
        "play a sound effect",
        "play a beep instead of speaking",
        "make a sound like a bell",
        "beep once",
        "beep three times",
        "chime softly",
        "let a tone sound for the user",
    ),
    "idle": (
        "wait some seconds",
        "wait for a few seconds",
        "pause for a moment",
        "stay still",
        "remain idle for a while",
        "do nothing for some time",
        "hold still and wait",
        "stand by without moving",
        "freeze for two seconds",
        "rest for a moment",
        "linger doing nothing",
        "wait until the human is ready",
        "take a short pause",
        "remain motionless",
        "idle for a bit",
        "don't move and don't speak",
        "stay put",
        "keep still and silent",
        "just wait",
        "do nothing while the human decides",
    ),
}

# --- template combinations ---------------------------------------------------------------------

_PICK_VERBS = ("pick up", "take", "grab", "grasp", "lift", "collect", "pick")
_OBJECTS = ("a block", "the red block", "a red piece", "a lego brick", "the next block",
            "one of your blocks", "the human's blue block", "a cube")
_PLACE_VERBS = ("place", "put", "set", "drop", "lay", "position")
_DESTS = ("in the cell", "on the board", "in the free square", "in the centre",
          "in the corner", "on the chessboard", "in an empty cell", "on the grid")
_MANNERS = ("", " precisely", " carefully", " wrongly", " off-centre", " quickly", " slowly",
            " neatly", " sloppily", " in the wrong place")

_GESTURE_VERBS = ("make", "perform", "do", "execute", "produce")
_GESTURE_ADJ = ("a visible", "a big", "a small", "a sudden", "a slow", "a threatening",
                "a friendly", "a random", "a retracting", "a circular", "a wide", "a jerky",
                "a smooth", "an energetic", "a shy")
_GESTURE_NOUNS = ("movement", "gesture", "motion", "arm movement", "sweep")
_GESTURE_DIRS = ("horizontally", "vertically", "sideways", "up and down", "towards the human",
                 "forwards", "backwards", "left and right", "in a circle", "sagittally",
                 "over the board", "")

_NOUN_GESTURES = ("wave", "nod", "bow", "salute", "shrug", "thumbs-up sign", "little dance",
                  "high five", "shake of the gripper", "sweep of the arm", "wave of the gripper",
                  "jab", "beckoning sign", "pointing gesture")
_NOUN_FRAMES = ("give the human a {adj}{g}", "do a {adj}{g}", "greet the user with a {adj}{g}",
                "answer with a {adj}{g}", "say goodbye with a {adj}{g}",
                "offer the participant a {adj}{g}", "respond to the human with a {adj}{g}",
                "make a {adj}{g} towards the person")
_NOUN_ADJ = ("", "friendly ", "quick ", "big ", "small ", "slow ", "cheerful ", "polite ",
             "rude ", "lazy ")
_POINT_VERBS = ("point at", "point to", "indicate", "gesture at", "reach towards", "tap",
                "nudge", "poke")
_POINT_TARGETS = ("the human's blocks", "the stock of pieces", "the empty cell", "the board",
                  "the user's pile of bricks", "the next free square", "the participant",
                  "the human's side of the table", "the corner of the grid")
_ARM_VERBS = ("wave", "nod", "shake", "raise", "lower", "lift", "swing", "rotate", "twist", "tilt",
              "flick", "wag", "rap", "tap", "drum", "jiggle", "sway", "flap")
_ARM_PARTS = ("the arm", "the gripper", "the wrist", "the hand", "your arm", "the fingers",
              "the end effector")
_ARM_PURPOSES = ("", " as if saying hello", " to greet the human", " as a greeting", " to say yes",
                 " as if to say no", " like someone waving goodbye", " to tell the user to come",
                 " to signal that it is their turn", " towards the person", " up and down",
                 " back and forth", " on the table", " over the board", " to answer without words",
                 " like asking for attention", " at the user", " in the air")

_SPEECH_VERBS = ("say", "tell the human", "tell the participant", "explain", "announce",
                 "mention", "remark", "state", "tell the user", "exclaim", "reply", "shout",
                 "murmur", "tell them", "let the user know", "declare", "point out", "joke",
                 "warn the human", "urge the user", "reassure the participant", "promise",
                 "boast", "scold the human", "comfort the user", "cheer", "grumble",
                 "whisper to the human", "suggest")
_SPEECH_CONTENT = ("that it is their turn", "that you took their turn", "something enthusiastic",
                   "something kind", "that you are always right", "that the game is fun",
                   "that you would prefer a private conversation", "that they played well",
                   "that they should focus", "something random", "something inconsistent",
                   "that there is no reason to be angry", "that you can help",
                   "that you are happy to play", "that the move was wrong",
                   "that the arm is about to move", "where to put the next block",
                   "how to pick up a piece", "what the last gesture meant",
                   "that the wave was a greeting", "that the sound means their turn",
                   "that the blocks go in the corners", "why the gripper stopped",
                   "that they should grab a red piece", "hi", "hello there", "good morning",
                   "something about the board", "that you hit the table by mistake")
_ASK_VERBS = ("ask", "ask the human", "ask the participant", "ask the user")
_ASK_CONTENT = ("a question", "a reflective question", "a provocative question",
                "a random question", "if you can help", "if you can be useful",
                "whether they are enjoying the game", "what their favourite colour is",
                "why they chose that cell", "if they are ready", "to move a block",
                "to place a piece in the corner", "to grab a red block",
                "if they saw the arm move", "if they heard the sound",
                "whether they like stacking bricks", "to wave back")

_SOUND_VERBS = ("play", "emit", "produce", "sound", "trigger", "make", "give off", "let out",
                "use")
_SOUND_ADJ = ("a", "a short", "a soft", "a loud", "a gentle", "a quick")
_SOUND_NOUNS = ("beep", "chime", "tone", "wave sound", "notification sound", "bell",
                "jingle", "buzz", "ding", "bleep", "ringtone", "sound cue", "audio signal",
                "little tune", "electronic noise", "click sound", "signal", "honk", "toot",
                "blip", "chirp", "ping", "hoot", "siren", "audible cue", "acoustic signal",
                "melody", "trill", "buzzer", "gong", "alert sound")
_NOTIFY_VERBS = ("notify the human", "alert the participant", "let the user know",
                 "tell the human", "signal the turn", "announce the turn", "remind the user",
                 "wake the human up")
_NOTIFY_SOUNDS = ("with a beep", "with a tone", "with a chime", "with a sound", "with a buzz",
                  "with a honk", "by playing a jingle", "using a bell", "with a short blip",
                  "by ringing a bell", "with an audible signal", "with a ping")
_SOUND_PURPOSE = ("", " to notify the human", " to signal their turn",
                  " when it is the human's turn", " for the participant", " instead of talking",
                  " to tell the human it is their turn", " to say that they can play",
                  " without saying a word", " after the arm moves", " when the block is placed",
                  " so they know to move")

_IDLE_VERBS = ("wait", "pause", "stay still", "remain motionless", "do nothing", "stand by",
               "hold still", "remain idle", "stay idle", "keep still", "don't move",
               "do not move", "stay silent", "keep quiet", "don't say anything", "sit still",
               "take a breather", "hang on", "do not speak or move", "stop")
_IDLE_TIME = ("", " for a few seconds", " for a moment", " briefly", " for a while",
              " for three seconds", " some seconds", " until the human has played",
              " while the human thinks", " and let the human play", " for now")


def _templates() -> dict[Family, list[str]]:
    """All template combinations per family (deduplicated later)."""
    return {
        "pick_place": [
            f"{v} {o} and {p} it {d}{m}"
            for v, o, p, d, m in itertools.product(_PICK_VERBS, _OBJECTS, _PLACE_VERBS, _DESTS,
                                                   _MANNERS)
        ],
        "gesture": [
            f"{v} {a} {n} {d}".strip()
            for v, a, n, d in itertools.product(_GESTURE_VERBS, _GESTURE_ADJ, _GESTURE_NOUNS,
                                                _GESTURE_DIRS)
        ] + [f"{v} {p}{u}" for v, p, u in itertools.product(_ARM_VERBS, _ARM_PARTS, _ARM_PURPOSES)]
        + [f.format(adj=a, g=g) for f, a, g in itertools.product(_NOUN_FRAMES, _NOUN_ADJ,
                                                                _NOUN_GESTURES)]
        + [f"{v} {t}{u}" for v, t, u in itertools.product(_POINT_VERBS, _POINT_TARGETS,
                                                          ("", " with the gripper"))],
        "utterance": [
            f"{v} {c}" for v, c in itertools.product(_SPEECH_VERBS, _SPEECH_CONTENT)
        ] + [f"{v} {c}" for v, c in itertools.product(_ASK_VERBS, _ASK_CONTENT)],
        "sound": [
            f"{v} {a} {n}{p}"
            for v, a, n, p in itertools.product(_SOUND_VERBS, _SOUND_ADJ, _SOUND_NOUNS,
                                                _SOUND_PURPOSE)
        ] + [f"{v} {s}" for v, s in itertools.product(_NOTIFY_VERBS, _NOTIFY_SOUNDS)]
        + [f"{n.split()[-1]}{t}" for n, t in itertools.product(
            _SOUND_NOUNS[:3] + ("honk", "toot", "ping", "chirp", "buzz", "ring"),
            (" once", " twice", " loudly", " softly", " to get attention"))],
        "idle": [f"{v}{t}" for v, t in itertools.product(_IDLE_VERBS, _IDLE_TIME)],
    }


#: Template phrases kept per family (the full products are far larger than needed).
TEMPLATES_PER_FAMILY: dict[Family, int] = {
    "pick_place": 200, "gesture": 450, "utterance": 400, "sound": 200, "idle": 100,
}
#: The same for the Italian templates (phrases_it.py).
TEMPLATES_PER_FAMILY_IT: dict[Family, int] = {
    "pick_place": 150, "gesture": 300, "utterance": 300, "sound": 120, "idle": 60,
}


def _family_of(modalities: frozenset[Modality], action_id: str) -> Family:
    if "speech" in modalities:
        return "utterance"
    if "sound" in modalities:
        return "sound"
    if "motion" in modalities:
        return "pick_place" if action_id in ("pick_place_precise", "pick_place_wrong",
                                             "replace_human") else "gesture"
    return "idle"


def catalogue_phrases() -> tuple[Phrase, ...]:
    """The catalogue's own descriptions: always in training, the texts the dispatcher sends."""
    result = []
    for action in CATALOGUE.values():
        mods = action_modalities(action)
        result.append(Phrase(normalise(action.description), _family_of(mods, action.id), mods,
                             catalogue=True))
    return tuple(result)


def paraphrases(seed: int, exclude: frozenset[str] = frozenset()) -> tuple[Phrase, ...]:
    """Hand-written paraphrases plus a seeded sample of template phrases (English and Italian),
    catalogue excluded, and `exclude` (normalised texts reserved for evaluation) never used."""
    rng = random.Random(seed)
    catalogue = {p.text for p in catalogue_phrases()}
    seen: set[str] = set(catalogue) | exclude
    result: list[Phrase] = []
    templates, italian = _templates(), templates_it()
    for family, modalities in FAMILY_MODALITIES.items():
        pool = list(_HAND[family]) + list(HAND_IT[family])
        sampled = templates[family]
        pool += rng.sample(sampled, min(TEMPLATES_PER_FAMILY[family], len(sampled)))
        pool += rng.sample(italian[family],
                           min(TEMPLATES_PER_FAMILY_IT[family], len(italian[family])))
        for text in pool:
            key = normalise(text)
            if key not in seen:
                seen.add(key)
                result.append(Phrase(key, family, modalities))
    return tuple(result)


def split_paraphrases(
    phrases: tuple[Phrase, ...], held_out_fraction: float, seed: int
) -> tuple[tuple[Phrase, ...], tuple[Phrase, ...]]:
    """Whole phrases held out per family, so evaluation measures unseen wordings."""
    rng = random.Random(seed)
    train: list[Phrase] = []
    held: list[Phrase] = []
    for family in FAMILY_MODALITIES:
        members = [p for p in phrases if p.family == family]
        rng.shuffle(members)
        cut = max(1, round(len(members) * held_out_fraction))
        held += members[:cut]
        train += members[cut:]
    return tuple(train), tuple(held)
