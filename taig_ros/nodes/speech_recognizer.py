"""speech_recognizer: the robot's ears, microphone audio to text (docs/voice.md).

::

    speech_recognizer --ros-args -r __ns:=/pepper \\
        -p grammars:=sim_robots.tasks.gpsr.language.speech_grammar:gpsr_grammars -p grammar:=gpsr

Subscribes ``audio/in`` (16 kHz mono S16LE in std_msgs/UInt8MultiArray), ``speech/frameset``
(latched: switches the active grammar), ``speech/speaking`` (std_msgs/Bool, latched: true
while the robot's loudspeaker plays) and the robot's own speech topic (``self_speech``,
std_msgs/String): audio is ignored while the robot speaks, so it does not hear itself — exactly
while ``speech/speaking`` is true once its speaker has published it, else for an estimate from
the words said.
Publishes every decoded utterance as a :class:`taig_interfaces_py.Heard` on ``speech/heard``,
and the text of a confident or confirmed one on each of ``outputs`` (``speech/text`` and
``dialogue/utterance`` by default). Below ``confirm_below`` it asks "Did you say …?" on ``say``,
listens with ``yesno`` for one answer and publishes the text (``confirmed`` true) only on yes.
Silence and noise publish nothing. The engine is :mod:`taig_ros.voice`; the grammars come from
the providers named by ``grammars`` (``module:function``), rebuilt when the library's
description (``library``) changes and, with ``graph_dir``, when ``dialogue/teaching`` goes empty
(a teaching ended, so a new graph's name is heard).

Threads: an audio chunk is queued in its callback; one drain at a time decodes the queue off
the spinning thread (:func:`taig_ros.spinning.run_detached`), in order, so decoding never holds
up the node's other callbacks (docs/decisions/threading.md). A chunk that is not a whole number
of samples, a grammar that does not exist, or a provider that fails on a new description is
logged and ignored: no input ends the node.
"""
from __future__ import annotations

import re
import threading
import time
from collections import deque
from pathlib import Path
from typing import Any

from std_msgs.msg import Bool, String, UInt8MultiArray

from taig_core import TaigError
from taig_core.phrases import BuilderPhrases, normalize_utterance
from taig_interfaces_py import Heard, LibraryDescription, names
from taig_ros.nodes.parameters import double_param, node_kwargs, string_param
from taig_ros.runtime import run_node
from taig_ros.spinning import Busy, NotSpinning, run_detached
from taig_ros.transport.endpoints import (
    LeanNode,
    Rejections,
    envelope_publisher,
    envelope_subscription,
    publish,
    short,
)
from taig_ros.voice import GrammarContext, Recognizer, load_providers

DEFAULT_PROVIDERS = "taig_ros.voice.dialogue:dialogue_grammars"
YESNO = "yesno"


class SpeechRecognizerNode(LeanNode):
    """The speech recogniser node (see the module docstring)."""

    def __init__(self, *, node_name: str = "speech_recognizer", namespace: str | None = None,
                 **node_options: Any) -> None:
        super().__init__(node_name, **node_kwargs(namespace, node_options))
        self.rejections = Rejections()
        p = self._declare
        self.providers = p("grammars", DEFAULT_PROVIDERS, "grammar providers, module:function, "
                           "comma-separated (later ones override grammars of the same name)")
        first = p("grammar", "", "the active grammar at start ('' = the first provided)")
        self.arena = p("arena", "", "GPSR arena directory, passed to the providers")
        library = p("library", "", "namespace of the primitive server whose library/description "
                    "feeds the dialogue grammar ('' = none)")
        self.graph_dir = p("graph_dir", "", "directory of taught graphs, whose names are heard")
        self.phrases_file = p("phrases", "", "Builder Phrases YAML ('' for the defaults)")
        outputs = p("outputs", "speech/text,dialogue/utterance",
                    "topics the text of confident or confirmed utterances goes to")
        self_speech = p("self_speech", "speech", "the robot's speech topic ('' = none)")
        say = p("say", "speech", "where the confirmation question is said ('' = nowhere)")
        self.confirm_below = self._declare_double(
            "confirm_below", 0.5, "confirm results below this confidence (1.0: every one)")
        self.confirm_timeout = self._declare_double("confirm_timeout", 8.0,
                                                    "seconds to wait for yes or no", 0.1, 600.0)
        self.speech_guard = self._declare_double("speech_guard", 0.5, "seconds after the "
                                                 "robot's speech is estimated done", 0.0, 60.0)
        self.words_per_second = self._declare_double("words_per_second", 2.5,
                                                     "how fast the robot speaks", 0.1, 20.0)
        self.fallback_below = self._declare_double("open_below", 0.2, "below this the open "
                                                   "vocabulary model is tried")
        phrases = (BuilderPhrases.from_yaml(self.phrases_file) if self.phrases_file
                   else BuilderPhrases())
        self._yes = re.compile(phrases.confirm_pos, re.IGNORECASE)
        self._library: LibraryDescription | None = None
        self.recognizer = self._build(first or None)
        self._lock = threading.Lock()
        # (chunk, muted): whether the robot was speaking is judged when the chunk arrives (the
        # stream's own time), not when a lagging decoder reaches it
        self._chunks: deque[tuple[bytes, bool]] = deque()
        self._draining = False
        self._mute_until = 0.0
        self._speech_end = 0.0  # when the robot's own speech is estimated to end (monotonic)
        self._pending: Heard | None = None
        self._pending_until = 0.0
        self._restore = self.recognizer.active

        self._heard = envelope_publisher(self, names.SPEECH_HEARD)
        text_qos = names.SPEECH_TEXT.qos.to_profile()
        self._outputs = [self.create_publisher(String, t.strip(), text_qos)
                         for t in outputs.split(",") if t.strip()]
        self._say = self.create_publisher(String, say, 10) if say.strip() else None
        self.create_subscription(UInt8MultiArray, names.AUDIO_IN.name, self._on_audio,
                                 names.AUDIO_IN.qos.to_profile())
        self.create_subscription(String, names.SPEECH_FRAMESET.name, self._on_frameset,
                                 names.SPEECH_FRAMESET.qos.to_profile())
        if self_speech.strip():
            self.create_subscription(String, self_speech, self._on_self_speech, 10)
        self._speaking: bool | None = None  # None: no speaker reports speech/speaking
        self.create_subscription(Bool, names.SPEECH_SPEAKING.name, self._on_speaking,
                                 names.SPEECH_SPEAKING.qos.to_profile())
        if library.strip():
            envelope_subscription(self, names.LIBRARY_DESCRIPTION, self._on_description,
                                  self.rejections,
                                  name=names.LIBRARY_DESCRIPTION.resolve(library.rstrip("/")))
        self._teaching = False
        if self.graph_dir:  # a graph taught here is heard by name once its teaching ends
            self.create_subscription(String, names.DIALOGUE_TEACHING.name, self._on_teaching,
                                     names.DIALOGUE_TEACHING.qos.to_profile())
        self.create_timer(0.25, self._tick)

    # --- set-up ---------------------------------------------------------------------------------
    def _declare(self, name: str, default: str, description: str) -> str:
        return str(self.declare_parameter(name, default, string_param(
            description, read_only=True)).value)

    def _declare_double(self, name: str, default: float, description: str, low: float = 0.0,
                        high: float = 1.0) -> float:
        return float(self.declare_parameter(name, default, double_param(
            description, low, high, read_only=True)).value)

    def _graph_names(self) -> tuple[str, ...]:
        if not self.graph_dir:
            return ()
        folder = Path(self.graph_dir)
        return tuple(sorted({f.stem for f in folder.glob("*") if f.suffix in
                             (".yaml", ".yml", ".json", ".txt", ".ig")})) if folder.is_dir() else ()

    def _build(self, active: str | None) -> Recognizer:
        context = GrammarContext(arena=self.arena, library=self._library,
                                 graph_names=self._graph_names(), phrases=self.phrases_file)
        try:
            grammars = load_providers(self.providers, context)
        except (ValueError, TaigError) as exc:
            raise TaigError(f"parameter 'grammars': {exc}") from exc
        if active is not None and active not in grammars:
            raise TaigError(f"parameter 'grammar': no grammar {active!r} "
                            f"(have: {', '.join(sorted(grammars))})")
        recognizer = Recognizer(grammars, active, fallback_below=self.fallback_below)
        log = self.get_logger()
        log.info(f"speech_recognizer: grammars {', '.join(grammars)} built in "
                 f"{recognizer.build_seconds:.1f} s; listening with {recognizer.active}")
        added = recognizer.pronunciations_added
        if added:
            log.info(f"voice: {len(added)} words not in the dictionary, pronounced offline "
                     f"({recognizer.pronouncer.source}): "
                     + ", ".join(f"{w} -> {p}" for w, p in sorted(added.items())))
        return recognizer

    # --- callbacks ------------------------------------------------------------------------------
    def _on_audio(self, msg: Any) -> None:
        with self._lock:
            self._chunks.append((bytes(msg.data), time.monotonic() < self._mute_until))
            if self._draining:
                return
            self._draining = True
        try:
            run_detached(self._drain)
        except (Busy, NotSpinning):
            self._drain()  # decoded here: late, but in order and nothing lost

    def _on_frameset(self, msg: Any) -> None:
        name = msg.data.strip()
        if name not in self.recognizer.grammars:
            self.get_logger().warning(f"ignored speech/frameset {short(name)}: no such grammar "
                                      f"(have: {', '.join(sorted(self.recognizer.grammars))})")
            return
        with self._lock:
            if self._pending is not None:
                self._restore = name  # taken once the confirmation is over
            else:
                self.recognizer.set_grammar(name)
        self.get_logger().info(f"listening with {name}")

    def _on_speaking(self, msg: Any) -> None:
        # the loudspeaker says when it plays: no estimate is needed any more
        with self._lock:
            self._speaking = bool(msg.data)
            now = time.monotonic()
            self._mute_until = float("inf") if self._speaking else now + self.speech_guard
            self._speech_end = now

    def _on_self_speech(self, msg: Any) -> None:
        # A loudspeaker plays sentences one after another: a sentence said while the robot is
        # still speaking starts when the one before it ends.
        words = len(msg.data.split())
        with self._lock:
            if self._speaking is not None:
                return  # speech/speaking tells when it plays
            start = max(time.monotonic(), self._speech_end)
            self._speech_end = start + words / self.words_per_second
            self._mute_until = max(self._mute_until, self._speech_end + self.speech_guard)

    def _on_description(self, description: LibraryDescription) -> None:
        if (self._library is not None
                and description.instance_id == self._library.instance_id):
            return
        self._library = description
        self._rebuild(f"library {description.library}")

    def _on_teaching(self, msg: Any) -> None:
        was, self._teaching = self._teaching, bool(msg.data.strip())
        if was and not self._teaching:
            self._rebuild("the graphs taught")

    def _rebuild(self, why: str) -> None:
        """Build the grammars again (off the spinning thread); the old ones stay on failure."""
        def rebuild() -> None:
            try:
                fresh = self._build(self.recognizer.active)
            except Exception as exc:  # noqa: BLE001 - keep the grammars we have
                self.get_logger().error(f"grammars not rebuilt for {why}: "
                                        f"{type(exc).__name__}: {exc}")
                return
            with self._lock:
                self.recognizer = fresh
        try:
            run_detached(rebuild)
        except (Busy, NotSpinning):
            rebuild()

    def _tick(self) -> None:
        with self._lock:
            now = time.monotonic()  # an answer is not awaited while the robot still speaks
            expired = (self._pending is not None and now > self._pending_until
                       and now >= self._mute_until)
        if expired:
            self.get_logger().info("no answer to the confirmation: the doubtful text is dropped")
            self._end_confirmation()
            self._speak("Please say it again.")

    # --- decoding -------------------------------------------------------------------------------
    def _drain(self) -> None:
        while True:
            with self._lock:
                if not self._chunks:
                    self._draining = False
                    return
                chunk, muted = self._chunks.popleft()
                confirming = self._pending is not None
                recognizer = self.recognizer
            if muted:
                recognizer.reset()
                continue
            try:
                heard = recognizer.feed(chunk, fallback=not confirming)
            except ValueError as exc:
                self.get_logger().warning(f"dropped an audio chunk: {exc}")
                continue
            except Exception as exc:  # noqa: BLE001 - no input ends the node
                self.get_logger().error(f"decoding failed: {type(exc).__name__}: {exc}")
                recognizer.reset()
                continue
            for one in heard:
                self._on_heard(one)

    def _on_heard(self, heard: Heard) -> None:
        self.get_logger().info(f"heard {short(heard.text)!r} ({heard.confidence:.2f}, "
                               f"{heard.grammar}{', open vocabulary' if heard.open_vocabulary else ''})")
        publish(self._heard, heard)
        with self._lock:
            pending = self._pending
        if pending is not None:
            if heard.grammar != YESNO:
                return
            if self._yes.fullmatch(normalize_utterance(heard.text)):
                self._end_confirmation()
                confirmed = Heard(text=pending.text, confidence=pending.confidence,
                                  grammar=pending.grammar,
                                  open_vocabulary=pending.open_vocabulary,
                                  utterance_id=pending.utterance_id, start=pending.start,
                                  duration=pending.duration, confirmed=True)
                publish(self._heard, confirmed)
                self._publish_text(confirmed.text)
            else:
                self._end_confirmation()
                self._speak("Please say it again.")
            return
        if heard.confidence >= self.confirm_below and self.confirm_below < 1.0:
            self._publish_text(heard.text)
            return
        if YESNO not in self.recognizer.grammars or self._say is None:
            self.get_logger().info(f"not sure of {short(heard.text)!r} "
                                   f"({heard.confidence:.2f}) and cannot ask: dropped")
            return
        with self._lock:
            self._pending = heard
            self._pending_until = time.monotonic() + self.confirm_timeout
            self._restore = self.recognizer.active
            self.recognizer.set_grammar(YESNO)
        self._speak(f"Did you say {heard.text}?")
        with self._lock:  # the answer is awaited from when the question has been said
            self._pending_until = max(self._pending_until,
                                      self._mute_until + self.confirm_timeout)

    def _end_confirmation(self) -> None:
        with self._lock:
            self._pending = None
            if self._restore in self.recognizer.grammars:
                self.recognizer.set_grammar(self._restore)

    def _publish_text(self, text: str) -> None:
        for publisher in self._outputs:
            publisher.publish(String(data=text))

    def _speak(self, text: str) -> None:
        if self._say is not None:
            self._say.publish(String(data=text))
            self._on_self_speech(String(data=text))  # heard or not, it is our own voice

    def close(self) -> None:
        """Nothing beyond the node's own entities to release."""


def main(args: list[str] | None = None) -> int:
    """Entry point ``speech_recognizer``."""
    return run_node(SpeechRecognizerNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
