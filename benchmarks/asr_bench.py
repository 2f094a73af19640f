"""Speech recognition on spoken GPSR commands and teaching dialogue (issue 22's proof).

Every utterance is synthesised offline by one of the simulated people's voices (flite,
:mod:`sim_robots.world.voices`), mixed with seeded room noise at each noise level
(:func:`sim_robots.world.room_audio.mix`: pink noise plus low babble; ``clean`` is no noise),
and decoded by the recogniser (:class:`taig_ros.voice.Recognizer`) with the grammar of its
frameset, as the ``speech_recognizer`` node does when the robot listens in that frameset.

Workloads (seeded):

- GPSR: ``--commands`` generated commands, half of the thesis set (frameset ``gpsr``) and half
  of the current RoboCup@Home set (``robocup``, chained commands included), each heard in its
  own frameset; plus ``--answers`` generated answers in each of ``yesno``, ``names`` and
  ``questions``;
- teaching: the human's lines of Fig. 5.4 (examples/teach_pepper_demo.py) and ``--teaching``
  generated teaching utterances (Builder Phrases and the search-and-deliver library's
  primitives, the Fig. 5.4 library), heard with the ``dialogue`` grammar.

Measures, overall and per frameset and noise level: word error rate (``jiwer``, over the
spoken words: numbers as words, no punctuation), exact-sentence rate, and **frame accuracy**:
for GPSR the frame parser's frame and parameters (every step of a chained command) of the heard
text equal those of the text said; for teaching, the Interactive Manager's reading (the Builder
Phrase that matches with its arguments, else the primitive and its arguments) is the same.
And the recogniser's real-time factor (decode CPU seconds / audio seconds) on this machine.

Aims (not test thresholds): frame accuracy >= 90 % clean and >= 80 % at 10 dB; teaching >= 95 %;
real-time factor <= 0.3.

The groups are interleaved, and ``--max-minutes`` (default 14) stops a run that would take
longer: the table's ``n`` and its last line say how many utterances were measured.

Run:  .venv/bin/python benchmarks/asr_bench.py                       # the full run
      .venv/bin/python benchmarks/asr_bench.py --commands 20 --teaching 10 --answers 5 \\
          --voices slt,rms --snr clean                                # a quick one
      ... --json out/asr_bench.json                                   # the numbers as JSON
"""
from __future__ import annotations

import argparse
import json
import random
import re
import sys
import time
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from examples.teach_pepper_demo import DIALOGUE  # noqa: E402
from sim_robots.tasks.gpsr.language import FrameParser, load_arena  # noqa: E402
from sim_robots.tasks.gpsr.language.frames import frame_to_json  # noqa: E402
from sim_robots.tasks.gpsr.language.generator import CommandGenerator  # noqa: E402
from sim_robots.world.room_audio import mix  # noqa: E402
from sim_robots.world.voices import PersonVoice  # noqa: E402
from taig_core.phrases import BuilderPhrases, normalize_utterance  # noqa: E402

_DIGITS = ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine")
_TEENS = ("ten", "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen",
          "eighteen", "nineteen")
_TENS = ("", "", "twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety")
_NUMBER = re.compile(r"\d*\.\d+|\d+")


def _integer_words(n: int) -> str:
    if n < 10:
        return _DIGITS[n]
    if n < 20:
        return _TEENS[n - 10]
    if n < 100:
        return _TENS[n // 10] + ("" if n % 10 == 0 else " " + _DIGITS[n % 10])
    return " ".join(_DIGITS[int(d)] for d in str(n))


def _number_words(match: re.Match) -> str:
    text = match.group(0)
    whole, _, fraction = text.partition(".")
    words = _integer_words(int(whole)) if whole else "zero"
    if fraction:
        words += " point " + " ".join(_DIGITS[int(d)] for d in fraction)
    return f" {words} "


def spoken(text: str) -> str:
    """``text`` as the words a speaker says and a recogniser writes: lower case, numbers as
    words ("0.78" -> "zero point seven eight"), ``_`` as a space, no punctuation."""
    text = _NUMBER.sub(_number_words, text.lower().replace("_", " "))
    text = re.sub(r"[^a-z' ]+", " ", text)
    return " ".join(text.split())


# --- what the text means ---------------------------------------------------------------------
def frame_reading(parser: FrameParser, text: str, frameset: str) -> Any:
    """The frame parser's frame(s) of ``text`` without the raw text: what must be the same."""
    steps = parser.steps(text, frameset)
    out = []
    for step in steps:
        body = frame_to_json(step)
        body.pop("raw", None)
        out.append(json.dumps(body, sort_keys=True))
    return tuple(out)


TEACHING_PHRASES = ("teach_you", "confirm_pos", "confirm_neg", "teaching_done", "h_if_cond",
                    "h_while_cond", "h_else", "h_end_if", "h_end_loop", "run_ig", "stop", "undo",
                    "what_can_you_do", "what_learned", "never_mind")


class TeachingReader:
    """The Interactive Manager's reading of a teaching utterance: the Builder Phrase that
    matches (in the manager's order) with its groups, a condition or action in it read as the
    library's primitive with its arguments; else the primitive the whole text matches."""

    def __init__(self) -> None:
        from sim_robots.tasks.search_and_deliver.library import SearchAndDeliverLibrary

        self.phrases = BuilderPhrases()
        self.library = SearchAndDeliverLibrary()

    def _primitive(self, text: str) -> tuple:
        for prim in self.library.primitives():
            try:
                if prim.matches(text):
                    return (prim.pid, tuple(spoken(str(a)) for a in prim.parse_args(text)))
            except Exception:  # noqa: BLE001 - a broken match function does not match
                continue
        return ("none",)

    def read(self, text: str) -> tuple:
        text = normalize_utterance(text)
        for key in TEACHING_PHRASES:
            m = self.phrases.match(key, text)
            if m is None:
                continue
            if key in ("h_if_cond", "h_while_cond"):
                return (key, bool(m.group("neg")), self._primitive(m.group("cmd")))
            return (key, *(spoken(g or "") for g in m.groups()))
        return self._primitive(text)


# --- workloads -------------------------------------------------------------------------------
@dataclass(frozen=True)
class Utterance:
    text: str
    frameset: str
    """The frameset the robot listens in (its grammar); ``dialogue`` for teaching."""
    group: str
    """Where it is reported: the frameset, ``fig5.4`` or ``teaching``."""


GRAPH_NAMES = ("spin search", "find me and remind me of a meeting", "greet the guest",
               "patrol the room", "fetch my keys")
ACTIONS = ("move forward {n} meters", "rotate {side} {x} radians", "mark person found",
           "what time is it", "state meeting time", "when is my meeting", "thank you",
           "say hello", "say no one is in front of me", "say the meeting is at noon")
CONDITIONS = ("human is visible", "person found", "person is found")


def teaching_utterances(n: int, rng: random.Random) -> list[str]:
    """``n`` teaching utterances from the Builder Phrases and the Fig. 5.4 library."""

    def action() -> str:
        return rng.choice(ACTIONS).format(n=rng.choice(("one", "two", "three", "0.5", "2")),
                                          side=rng.choice(("left", "right")),
                                          x=rng.choice(("0.78", "1.5", "one", "three", "2")))

    makers = [
        lambda: f"i will teach you to {rng.choice(GRAPH_NAMES)}",
        lambda: rng.choice(("yes", "no")),
        lambda: f"if {rng.choice(('', 'not '))}{rng.choice(CONDITIONS)}",
        lambda: f"while {rng.choice(('', 'not '))}{rng.choice(CONDITIONS)}",
        lambda: rng.choice(("else", "end if", "end loop", "done learning")),
        lambda: f"run {rng.choice(GRAPH_NAMES)}",
        action, action, action,
        lambda: rng.choice(("stop", "undo", "what can you do", "what have you learned",
                            "never mind")),
    ]
    return [rng.choice(makers)() for _ in range(n)]


def workloads(args: argparse.Namespace, parser: FrameParser) -> list[Utterance]:
    """Every utterance, the groups interleaved (round robin), so that a run cut short by
    ``--max-minutes`` has measured every group on a share of its utterances."""
    generator = CommandGenerator(parser.grammar, seed=args.seed)
    half = args.commands // 2
    groups = [[Utterance(c.text, "gpsr", "gpsr")
               for c in generator.generate_many(args.commands - half, "gpsr")],
              [Utterance(c.text, "robocup", "robocup")
               for c in generator.generate_many(half, "robocup")]]
    for frameset in ("yesno", "names", "questions"):
        groups.append([Utterance(c.text, frameset, frameset)
                       for c in generator.generate_many(args.answers, frameset)])
    if not args.no_teaching:
        groups.append([Utterance(line, "dialogue", "fig5.4") for line in DIALOGUE])
        groups.append([Utterance(text, "dialogue", "teaching") for text in
                       teaching_utterances(args.teaching, random.Random(args.seed))])
    longest = max((len(g) for g in groups), default=0)
    return [g[i] for i in range(longest) for g in groups if i < len(g)]


# --- the recogniser --------------------------------------------------------------------------
def make_recognizer(arena: str) -> Any:
    """The recogniser with the GPSR framesets' grammars and the dialogue grammar of the Fig.
    5.4 library, as the nodes of ``make gpsr VOICE=1`` and ``make teach VOICE=1`` build them."""
    from taig_ros.voice import GrammarContext, Recognizer, load_providers

    context = GrammarContext(arena=arena)
    library = _fig54_description()
    if library is not None:
        context = GrammarContext(arena=arena, library=library, graph_names=tuple(
            name.replace(" ", "_") for name in GRAPH_NAMES))
    grammars = load_providers(
        "sim_robots.tasks.gpsr.language.speech_grammar:gpsr_grammars,"
        "taig_ros.voice.dialogue:dialogue_grammars", context)
    return Recognizer(grammars, active="gpsr")


def _fig54_description() -> Any:
    """The search-and-deliver library's description (what a primitive server publishes)."""
    try:
        from sim_robots.tasks.search_and_deliver.library import SearchAndDeliverLibrary
        from taig_ros.transport.library_description import describe_library
    except ImportError:
        return None
    return describe_library(SearchAndDeliverLibrary(), None, "/pepper", "asr_bench")


# --- measuring -------------------------------------------------------------------------------
@dataclass
class Tally:
    refs: list[str] = field(default_factory=list)
    hyps: list[str] = field(default_factory=list)
    exact: int = 0
    frames: int = 0

    def add(self, ref: str, hyp: str, exact: bool, frame: bool) -> None:
        self.refs.append(ref)
        self.hyps.append(hyp)
        self.exact += exact
        self.frames += frame

    def row(self) -> dict[str, Any]:
        import jiwer

        n = len(self.refs)
        # jiwer refuses empty references; every reference here has words
        wer = jiwer.wer(self.refs, [h if h else "<nothing>" for h in self.hyps]) if n else 0.0
        return {"n": n, "wer": wer, "exact": self.exact / n if n else 0.0,
                "frame": self.frames / n if n else 0.0}


def run(args: argparse.Namespace) -> dict[str, Any]:
    arena = load_arena(args.arena)
    parser = FrameParser(arena)
    reader = TeachingReader()
    items = workloads(args, parser)
    voices = [PersonVoice(v) for v in args.voices.split(",")]
    levels: list[float | None] = [None if s == "clean" else float(s)
                                  for s in args.snr.split(",")]
    started = time.perf_counter()
    recognizer = make_recognizer(str(arena.directory))
    build = time.perf_counter() - started
    tallies: dict[tuple[str, str], Tally] = defaultdict(Tally)
    decode_cpu = audio_s = 0.0
    misses: list[dict[str, Any]] = []
    meaning: dict[tuple[str, str], Any] = {}
    budget = time.perf_counter() + 60 * args.max_minutes if args.max_minutes else None
    done = 0
    for index, item in enumerate(items):
        if budget is not None and time.perf_counter() > budget:
            print(f"  --max-minutes reached after {index} of {len(items)} utterances",
                  file=sys.stderr, flush=True)
            break
        done = index + 1
        speakers = voices if args.every_voice else [voices[index % len(voices)]]
        for voice, level in ((v, x) for v in speakers for x in levels):
            if budget is not None and time.perf_counter() > budget and level != levels[0]:
                break  # out of time within an utterance: the levels done so far count
            speech = voice.speak(item.text)
            label = "clean" if level is None else f"{level:g} dB"
            clip = mix(speech, level, seed=args.seed * 7919 + index)
            samples = (np.clip(clip, -1, 32767 / 32768) * 32768).astype(np.int16)
            cpu = time.process_time()
            heard = recognizer.decode(samples, item.frameset)
            decode_cpu += time.process_time() - cpu
            audio_s += len(samples) / 16000
            ref, hyp = spoken(item.text), spoken(heard.text)
            if item.frameset == "dialogue":
                key = ("dialogue", item.text)
                if key not in meaning:
                    meaning[key] = reader.read(item.text)
                same = reader.read(heard.text) == meaning[key]
            else:
                key = (item.frameset, item.text)
                if key not in meaning:
                    meaning[key] = frame_reading(parser, item.text, item.frameset)
                same = frame_reading(parser, heard.text, item.frameset) == meaning[key]
            for group in (item.group, "gpsr all" if item.frameset != "dialogue"
                          else "teaching all"):
                tallies[(group, label)].add(ref, hyp, ref == hyp, same)
            if not same and len(misses) < args.show_misses:
                misses.append({"said": item.text, "heard": heard.text, "voice": voice.label,
                               "noise": label, "confidence": round(heard.confidence, 3)})
        if args.progress and (index + 1) % 25 == 0:
            print(f"  {index + 1}/{len(items)} utterances", file=sys.stderr, flush=True)
    rows = {f"{group} | {label}": tally.row() for (group, label), tally in tallies.items()}
    return {"rows": rows, "rtf": decode_cpu / audio_s if audio_s else 0.0,
            "audio_s": audio_s, "decode_cpu_s": decode_cpu, "grammar_build_s": build,
            "utterances": done, "planned": len(items), "voices": [v.label for v in voices],
            "levels": ["clean" if x is None else f"{x:g} dB" for x in levels],
            "misses": misses, "wall_s": time.perf_counter() - started}


GROUP_ORDER = ("gpsr all", "gpsr", "robocup", "yesno", "names", "questions", "teaching all",
               "fig5.4", "teaching")


def table(result: dict[str, Any]) -> str:
    lines = ["| set | noise | n | WER | exact | frame acc. |", "|---|---|---:|---:|---:|---:|"]

    def order(key: str) -> tuple:
        group, label = key.split(" | ")
        return (GROUP_ORDER.index(group) if group in GROUP_ORDER else 99,
                result["levels"].index(label))

    for key in sorted(result["rows"], key=order):
        group, label = key.split(" | ")
        r = result["rows"][key]
        lines.append(f"| {group} | {label} | {r['n']} | {100 * r['wer']:.1f} % | "
                     f"{100 * r['exact']:.1f} % | {100 * r['frame']:.1f} % |")
    lines.append("")
    lines.append(f"real-time factor {result['rtf']:.3f} (decode CPU {result['decode_cpu_s']:.1f} s "
                 f"for {result['audio_s']:.1f} s of audio); grammars built in "
                 f"{result['grammar_build_s']:.1f} s; {result['utterances']} of "
                 f"{result['planned']} utterances x "
                 f"{len(result['levels'])} noise levels; voices {', '.join(result['voices'])}; "
                 f"wall {result['wall_s']:.0f} s")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--commands", type=int, default=200,
                    help="GPSR commands, half thesis set, half RoboCup set (default 200)")
    ap.add_argument("--answers", type=int, default=20,
                    help="answers per frameset yesno, names, questions (default 20)")
    ap.add_argument("--teaching", type=int, default=100,
                    help="generated teaching utterances (default 100)")
    ap.add_argument("--no-teaching", action="store_true", help="GPSR only")
    ap.add_argument("--voices", default="slt,rms,awb",
                    help="flite voices, in turn (default slt,rms,awb)")
    ap.add_argument("--snr", default="clean,10", help="noise levels: clean and/or SNR dB")
    ap.add_argument("--every-voice", action="store_true",
                    help="every utterance in every voice (default: the voices take turns)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--arena", default=None)
    ap.add_argument("--show-misses", type=int, default=12, help="frame misses to print")
    ap.add_argument("--json", default=None, metavar="FILE", help="write the numbers as JSON")
    ap.add_argument("--progress", action="store_true")
    ap.add_argument("--max-minutes", type=float, default=14.0,
                    help="stop adding utterances after this wall time (0: no limit; default "
                    "14, the machine's benchmark budget); the table says how many were done")
    args = ap.parse_args(argv)
    result = run(args)
    print(table(result))
    if result["misses"]:
        print("\nsome misses (said -> heard):")
        for m in result["misses"]:
            print(f"  [{m['voice']}, {m['noise']}, {m['confidence']}] {m['said']!r} -> "
                  f"{m['heard']!r}")
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(result, indent=1), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
