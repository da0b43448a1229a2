"""The instruction language: text ⇄ Instruction, with errors that name the closest valid words.

The seed's second-generation language (section 5.4.1.1): an imperative sentence of a verb, a
feature, an optional preposition and reference, and (for pour and wait) an amount. Parsing is
driven by the verb; object names are checked against a `Lexicon` (the scenario's names) when one
is given, so a typo gets the nearest valid names instead of a silent miss.

People do not type the canonical forms (issue 15): they write `Pick up the blue disk.`, `grab the
knife`, `put the cup onto the table`, `put down the cup on the table` or `put newspaper down in trash`
(the seed's own examples, Figure 5.3), `pour olive oil into sauce pan 2tbs` (Figure 6.12). So before
the verb-driven parse a sentence is tidied (case, spaces, trailing punctuation, "please"), phrasal
orders are brought into the canonical order, and in every name slot a leading article is dropped;
verbs, relations and units have synonyms. The canonical text of the result (`Instruction.text`) is
what gets recorded and echoed, and parsing a canonical text gives it back unchanged.
"""

from __future__ import annotations

import difflib
import functools
from collections.abc import Callable, Iterable
import re
from dataclasses import dataclass, field

from executive.errors import InputError
from executive.vocabulary import CALL_RE, GRIPPERS, VERBS, Instruction, SubtaskCall

#: synonyms a person may type → canonical verb
VERB_SYNONYMS: dict[str, str] = {
    "go to": "move to", "goto": "move to", "move": "move to", "drive to": "move to", "walk to": "move to",
    "navigate to": "move to", "head to": "move to", "approach": "move to", "move over to": "move to",
    "go back to": "move to", "return to": "move to", "come back to": "move to", "get back to": "move to",
    "move back to": "move to", "head back to": "move to", "drive back to": "move to", "walk over to": "move to",
    "pickup": "pick up", "grab": "pick up", "grasp": "pick up", "take": "pick up", "get": "pick up",
    "lift": "pick up", "take hold of": "pick up",
    "place": "put", "drop": "put", "set": "put", "lay": "put",
    "switch on": "turn on", "switch off": "turn off",
    "mix": "stir", "cut": "chop", "dice": "chop", "slice": "chop", "chop up": "chop", "cut up": "chop",
    "light": "turn on", "shut off": "turn off", "shut": "close", "go over to": "move to", "come to": "move to",
    "go near": "move to", "move towards": "move to", "go towards": "move to", "let go of": "put",
    "pour out": "pour", "wait for": "wait", "pour in": "pour",
    "go into": "move to", "go in to": "move to", "go inside": "move to", "enter": "move to", "go over": "move to",
    "bring": "pick up", "carry": "pick up", "take up": "pick up",
    "toss": "put", "throw": "put", "chuck": "put", "stick": "put", "pop": "put",
    "tip": "pour", "tip in": "pour", "empty": "pour", "dump": "pour", "dump in": "pour", "splash": "pour",
    "finished": "done", "finish": "done", "all done": "done", "i am done": "done", "that's it": "done",
    # how people say they are through (the Finished button), apostrophe or not
    **{f"{who} {be} {word}": "done" for who, be in (("i", "am"), ("we", "are")) for word in ("done", "finished")},
    **{f"{contracted} {word}": "done" for contracted in ("i'm", "im", "we're", "were") for word in ("done", "finished")},
    "all finished": "done", "that is it": "done", "thats it": "done", "that's all": "done", "that is all": "done",
    "we're through": "done", "i'm through": "done", "the end": "done",
}

#: words a person may put before a name; dropped when the name is not found with them
ARTICLES = ("the", "a", "an", "your", "that", "this", "my", "our", "any", "another", "some", "one")

#: words that stand for the thing named last (`pick up cup 1`, then `put it on the table`)
PRONOUNS = ("it", "them", "this one", "that one", "everything", "it all", "all of it")
#: size words → which end of a kind's sizes they pick ("the small disk" of three: the smallest)
SIZE_WORDS = {"small": "min", "smallest": "min", "smaller": "min", "little": "min", "tiny": "min",
              "big": "max", "biggest": "max", "bigger": "max", "large": "max", "largest": "max", "larger": "max",
              "middle": "mid", "medium": "mid", "mid-sized": "mid", "medium-sized": "mid", "middle-sized": "mid"}
#: colour words a person may say before a kind ("the teal box"): never dropped as a mere adjective
COLOUR_WORDS = frozenset("red green blue yellow purple orange pink brown black white grey silver gold teal turquoise "
                         "cyan magenta violet beige cream olive navy maroon lime indigo".split())
COLOUR_SYNONYMS = {"gray": "grey", "golden": "gold", "lilac": "purple",
                   "aqua": "turquoise", "cyan": "turquoise"}
#: side words → which end of a kind's fixtures, seen from the robot's home ("the left bin": the leftmost)
SIDE_WORDS = {"left": "max", "leftmost": "max", "left-hand": "max", "left hand": "max",
              "right": "min", "rightmost": "min", "right-hand": "min", "right hand": "min"}
#: verbs whose object is a fixture they work (so "it" is the fixture named last)
FIXTURE_VERBS = ("turn on", "turn off", "open", "close")

#: relation words `put` takes → canonical relation (longest first when splitting)
RELATION_SYNONYMS: dict[str, str] = {
    "on": "on", "onto": "on", "on to": "on", "on top of": "on", "upon": "on",
    "in": "in", "into": "in", "inside": "in", "inside of": "in",
    "left of": "left of", "to the left of": "left of", "right of": "right of", "to the right of": "right of",
    "on the left of": "left of", "on the right of": "right of", "to the left side of": "left of",
    "to the right side of": "right of", "on the left side of": "left of", "on the right side of": "right of",
    "left side of": "left of", "right side of": "right of", "at the left of": "left of", "at the right of": "right of",
    "in the middle of": "on", "in the centre of": "on", "in the center of": "on", "on the middle of": "on",
    "at": "on",  # put the plate at placemat 1
}
#: the relation words, longest first ("on top of" before "on"): what a sentence may end in
_RELATIONS_LONGEST_FIRST = tuple(sorted(RELATION_SYNONYMS, key=len, reverse=True))
#: relation words that name no side; a `put` with one is refused saying which relations there are
SIDELESS = ("next to", "beside", "besides", "by", "near", "alongside", "close to", "behind", "in front of", "under",
            "below", "beneath")

#: everyday words for a world's things → the word the scenarios use (applied only when the world has it)
NAME_SYNONYMS: dict[str, str] = {
    "fridge": "refrigerator", "icebox": "refrigerator", "cooker": "stove", "hob": "stove",
    "saucepan": "sauce pan", "basin": "sink", "worktop": "counter",
    "countertop": "counter", "kitchen counter": "counter", "kitchen table": "dining table",
    "pot": "sauce pan", "cooking pot": "sauce pan", "frying pan": "sauce pan", "burner": "stove",
    "cooktop": "stove", "range": "stove", "chopping board": "cutting board", "chicken stock": "chicken broth",
    "stock": "chicken broth", "parmesan": "parmesan cheese", "parmigiano": "parmesan cheese",
    "door": "refrigerator", "fridge door": "refrigerator", "risotto": "sauce pan", "heat": "stove", "stove top": "stove",
    "stovetop": "stove", "gas": "stove", "place mat": "placemat",
}

#: everyday words for a *kind* of thing a world has several of → the kind's word there ("the fork": the
#: table-setting world rolls its silverware, so a fork is one of its silverware rolls); only where the
#: world has the kind and no name of that word
KIND_SYNONYMS: dict[str, str] = {
    "fork": "silverware roll", "knife": "silverware roll", "spoon": "silverware roll",
    "cutlery": "silverware roll", "silverware": "silverware roll", "utensils": "silverware roll",
    "napkin": "silverware roll", "flatware": "silverware roll", "roll": "silverware roll",
    "mug": "cup", "glass": "cup", "dish": "plate", "mat": "placemat", "place mat": "placemat",
}

#: what a thing stands in, said around its name ("the oil bottle", "the jar of rice", "the fridge door")
CONTAINER_WORDS = ("bottle", "jar", "carton", "container", "can", "bag", "box", "packet", "tub", "pack", "door",
                   "cup", "bowl", "pile")

#: number words a person types for a name's number or an amount
NUMBER_WORDS = {w: i for i, w in enumerate(
    "zero one two three four five six seven eight nine ten eleven twelve".split())}
ORDINALS = {w: i + 1 for i, w in enumerate(
    "first second third fourth fifth sixth seventh eighth ninth tenth eleventh twelfth".split())}
#: words before a number that only say "number" ("placemat #2", "plate no. 3", "cup number 4")
_NUMBER_MARK = re.compile(r"(?:#|no\.? |nr\.? |number )(\d+)\b")
#: articles that let the robot choose any one of a kind ("grab a cup" with six in reach)
INDEFINITE = ("a", "an", "any", "another", "one", "some")

#: unit words → canonical unit
_UNITS = {"tbsp": "tbsp", "tbs": "tbsp", "tbsps": "tbsp", "tablespoon": "tbsp", "tablespoons": "tbsp",
          "cup": "cup", "cups": "cup", "min": "min", "mins": "min", "minute": "min", "minutes": "min",
          "s": "s", "sec": "s", "secs": "s", "second": "s", "seconds": "s"}

AMOUNT_UNITS = ("tbsp", "cup")
DURATION_UNITS = ("min", "s")
_AMOUNT_RE = re.compile(r"^(?:(\d+)/(\d+)|(\d+(?:\.\d+)?))\s*(tbsps?|tbs|tablespoons?|cups?)\.?$")
_DURATION_RE = re.compile(r"^(?:for )?(\d+(?:\.\d+)?)\s*(mins?|minutes?|s|secs?|seconds?)\.?$")
#: an amount at the end of a pour sentence (the number may touch its unit: `2tbs`, as in Figure 6.12)
_AMOUNT_TAIL = r"(all|\d+(?:\.\d+)?(?:/\d+)?\s*(?:tbsps?|tbs|tablespoons?|cups?)\.?)"

VALID_AMOUNTS_TEXT = "N tbsp, N cup, N/M cup or all (e.g. 2 tbsp, 1/2 cup, all)"
VALID_DURATIONS_TEXT = "N min or N s (e.g. wait 5 min, wait 30 s)"


class LanguageError(InputError, ValueError):
    """A sentence that is not an instruction; the message says what was wrong and what is valid.
    An input error (exit 2 wherever it reaches the command line); still a ValueError for callers
    that parse."""

    def __init__(self, message: str, suggestions: list[str] | None = None) -> None:
        super().__init__(message)
        self.suggestions = suggestions or []


@dataclass(frozen=True)
class Lexicon:
    """The names a world offers: movable objects, fixtures, verbs allowed.

    Empty sets mean "anything goes" (parsing without a scenario, e.g. in the decision layer).
    """

    objects: frozenset[str] = field(default_factory=frozenset)
    fixtures: frozenset[str] = field(default_factory=frozenset)
    verbs: tuple[str, ...] = VERBS
    subtasks: frozenset[str] = field(default_factory=frozenset)
    #: (movable object, its volume in m³): what "the small disk" and "the largest bowl" go by
    sizes: frozenset[tuple[str, float]] = field(default_factory=frozenset)
    #: (room, the fixtures in it): a room is no place to move to, but the refusal can name what is in it
    rooms: frozenset[tuple[str, tuple[str, ...]]] = field(default_factory=frozenset)
    #: the fixtures things go `in` (bins, a sink, a refrigerator), for the steps a refusal spells out
    insides: frozenset[str] = field(default_factory=frozenset)
    #: (fixture, how far left of the robot's home it stands, metres): what "the left bin" goes by
    sides: frozenset[tuple[str, float]] = field(default_factory=frozenset)
    #: (name, its colour's word): what "the white bin", "the red one" and "the yellow cup" go by
    colours: frozenset[tuple[str, str]] = field(default_factory=frozenset)

    # Derived tables, made once per lexicon (cached_property writes the frozen instance's __dict__):
    # every instruction on the command's critical path looks names up here (measured: parse took
    # ~75 µs in the daemon, most of it rebuilding these per call).
    @functools.cached_property
    def names(self) -> frozenset[str]:
        return self.objects | self.fixtures

    @functools.cached_property
    def _by_lower(self) -> dict[str, str]:
        return {n.lower(): n for n in self.names}

    @functools.cached_property
    def _objects_by_lower(self) -> dict[str, str]:
        return {n.lower(): n for n in self.objects}

    @functools.cached_property
    def _fixtures_lower(self) -> frozenset[str]:
        return frozenset(n.lower() for n in self.fixtures)

    @functools.cached_property
    def _name_words(self) -> frozenset[str]:
        return frozenset(w for n in self._by_lower for w in n.split(" "))

    @functools.cached_property
    def _object_words(self) -> frozenset[str]:
        return frozenset(w for n in self._objects_by_lower for w in n.split(" "))

    @functools.cached_property
    def _rooms(self) -> dict[str, tuple[str, ...]]:
        return {r.lower(): fixtures for r, fixtures in self.rooms}

    @functools.cached_property
    def _reads(self) -> dict[str, tuple[str, str]]:
        """Instruction text → (verb, rest), filled by `_read`."""
        return {}

    @functools.cached_property
    def _sizes(self) -> dict[str, float]:
        return dict(self.sizes)

    @functools.cached_property
    def _colours(self) -> dict[str, str]:
        return {n: c.lower() for n, c in self.colours}

    @functools.cached_property
    def _typo_words(self) -> tuple[str, ...]:
        return tuple(w for w in self._name_words if len(w) >= 3 and w.isalpha())

    def _typo(self, word: str) -> str | None:
        """The one word of the world's names that `word` is a slip of the keyboard for ("turqoise" →
        "turquoise"); None for a word names have, a short or non-alphabetic word, or no single close one."""
        if len(word) < 3 or not word.isalpha() or word in self._name_words or word in ARTICLES:
            return None
        close = difflib.get_close_matches(word, self._typo_words, n=2, cutoff=0.8)
        if len(close) == 1 or len(close) == 2 and difflib.SequenceMatcher(None, word, close[0]).ratio() > \
                difflib.SequenceMatcher(None, word, close[1]).ratio():
            return close[0]
        return None

    def is_colour(self, word: str) -> bool:
        """A colour word, the world's own or an everyday one ("teal" names no box but is no filler word)."""
        word = COLOUR_SYNONYMS.get(word, word)
        return word in COLOUR_WORDS or any(word in c.split(" ") for c in self._colours.values())

    def by_colour(self, word: str, movable: bool = False) -> tuple[str, ...] | None:
        """The names "the white bin", "the red one", "the yellow cups" mean: those of the kind (any thing for
        "one") whose colour has that word; None when the words start with no colour or name no kind.
        A colour nothing of the kind has is refused, saying the kind's colours."""
        words = " ".join(word.lower().split()).split(" ")
        if len(words) < 2 or not self.is_colour(words[0]):
            return None
        colour, kind = COLOUR_SYNONYMS.get(words[0], words[0]), " ".join(words[1:])
        pool = self.lower_names(movable)
        if kind in ("one", "ones", "thing", "things"):
            if words[0] in self._name_words:
                return None  # "the white one" with a white wine: the name's word wins
            members: tuple[str, ...] = tuple(sorted(n for n in pool.values() if n in self._colours))
        else:
            named = pool.get(kind) or pool.get(self._everyday(kind).lower())  # "the black stove": one thing
            kind = kind if named else KIND_SYNONYMS.get(kind, kind)
            members = (named,) if named else (self.kind_of(kind, movable) or self.kind_of(kind.removesuffix("s"), movable))
        if not members:
            return None
        hits = tuple(n for n in members if colour in self._colours.get(n, "").split(" "))
        if not hits:
            said = "one" if kind in ("one", "ones", "thing", "things") else kind
            by = {}
            for n in members:
                if n in self._colours:
                    by.setdefault(self._colours[n], []).append(n)
            known = "; ".join(f"{', '.join(ns)} {'is' if len(ns) == 1 else 'are'} {c}" for c, ns in by.items())
            raise LanguageError(f"there is no {colour} {said} here" + (f"; {known}" if known else "")
                                + f"; say which, e.g. '{members[0]}'", list(members))
        return hits

    def lower_names(self, movable: bool = False) -> dict[str, str]:
        """Lower-cased name → the scenario's spelling, of the objects (`movable`) or of every name."""
        return self._objects_by_lower if movable else self._by_lower

    def canonical(self, name: str, role: str, *, movable: bool = False) -> str:
        """The scenario's spelling of `name`, or a LanguageError naming the closest valid names."""
        pool = self.objects if movable else self.names
        if not pool:
            return name
        by_lower = self.lower_names(movable)
        hit = by_lower.get(name.lower())
        if hit is not None:
            return hit
        name = self._everyday(name)
        hit = by_lower.get(name.lower())
        if hit is not None:
            return hit
        sized = self._sized_name(name, by_lower)
        if sized is not None:
            return sized
        if movable and name.lower() in self._fixtures_lower:
            raise LanguageError(
                f"'{name}' is a fixture and cannot be the {role}; movable objects are: "
                f"{', '.join(sorted(self.objects))}")
        close = difflib.get_close_matches(name.lower(), list(by_lower), n=3, cutoff=0.5)
        closest = [by_lower[c] for c in close]
        hint = f" Did you mean {' or '.join(repr(c) for c in closest)}?" if closest else ""
        raise LanguageError(
            f"unknown {role} '{name}'.{hint} Valid {'objects' if movable else 'names'}: "
            f"{', '.join(sorted(pool))}", closest)


    def _sized_name(self, words: str, by_lower: dict[str, str]) -> str | None:
        """'the small blue disk': a size word before a whole name is checked against the name's kind
        ("blue disk" is the smallest "disk"): the name when it agrees or says nothing checkable (sizes
        tie), a LanguageError naming the one the size word picks when it contradicts; None when the
        words are not a size word and a name."""
        adjective, _, rest = " ".join(words.lower().split()).partition(" ")
        if adjective not in SIZE_WORDS or not rest:
            return None
        hit = by_lower.get(rest) or by_lower.get(self._everyday(rest).lower())
        if hit is None:
            return None
        kind = hit.split()[-1]
        picked = self.by_size(f"{adjective} {kind}")
        if picked is None or picked == hit:
            return hit
        raise LanguageError(f"'{words}': the {adjective} {kind} is {picked}, not {hit}; say '{picked}' or"
                            f" '{hit}'", [picked, hit])

    def kind_of(self, word: str, movable: bool = False) -> tuple[str, ...]:
        """The names a word could mean by their first or last words ("plate" → plate 1 … plate 6,
        "disk" → every disk); empty when it names nothing."""
        low = " ".join(word.lower().split())
        if not low:
            return ()
        names = self.lower_names(movable)
        return tuple(sorted(n for key, n in names.items() if key.startswith(low + " ") or key.endswith(" " + low)))

    def by_size(self, word: str, exclude: tuple[str, ...] = (), movable: bool = False) -> str | None:
        """The object "the smallest disk", "the big bowl", "the middle disk" names: the one of the kind
        with the extreme (or, of exactly three, the middle) size; None when the words say no such thing
        or sizes tie. `movable` (a slot only a movable thing fills, "pick up the middle one"): a fixture's
        word ("middle peg") does not take the size word away."""
        adjective, _, kind = " ".join(word.lower().split()).partition(" ")
        order = SIZE_WORDS.get(adjective)
        if order is None or not kind:
            return None
        sizes = self._sizes
        words = self._object_words if movable else self._name_words
        if kind in ("one", "ones", "thing") and adjective in words:
            return None  # "the middle one" with a middle peg: the name's word wins (where a peg can be meant)
        members = tuple(sorted(sizes)) if kind in ("one", "ones", "thing") else self.kind_of(kind, movable=True)
        # "the biggest one": of every object; `exclude`: not what the robot already holds when picking up
        ranked = sorted((sizes[n], n) for n in members if n in sizes and n not in exclude)
        if len(ranked) < 2 or len({v for v, _ in ranked}) != len(ranked):
            return None
        if order == "mid":
            return ranked[1][1] if len(ranked) == 3 else None
        return ranked[0][1] if order == "min" else ranked[-1][1]

    def by_side(self, word: str, sides: Callable[[], Iterable[tuple[str, float]]] | None = None) -> str | None:
        """The fixture "the left bin" / "the right-hand bin" names: of the kind's fixtures, the one furthest to
        that side seen from the robot's home; None when the words say no side or the two ends tie.
        `sides`, a function giving (name, metres left of home) instead of the fixtures' own (called only
        after a side word): the movable things where they lie now ("the leftmost box")."""
        low = " ".join(word.lower().split())
        side = next((w for w in sorted(SIDE_WORDS, key=len, reverse=True) if low.startswith(w + " ")), None)
        if side is None:
            return None
        lateral = dict(self.sides if sides is None else sides())
        ranked = sorted((lateral[n], n) for n in self.kind_of(low[len(side) + 1:], movable=sides is not None)
                        if n in lateral)
        if len(ranked) < 2 or abs(ranked[0][0] - ranked[-1][0]) < 0.05:
            return None
        if SIDE_WORDS[side] == "min":
            ranked.reverse()
        tied = [n for v, n in ranked if abs(v - ranked[-1][0]) < 0.05]
        if len(tied) > 1:
            if sides is not None:  # things side by side: only the instructor knows which
                raise LanguageError(f"'{word}': {' and '.join(sorted(tied))} are about as far {side.split('-')[0]}"
                                    f" (within 5 cm); say which, e.g. '{sorted(tied)[0]}'", sorted(tied))
            return None
        return ranked[-1][1]

    def spellings(self, name: str) -> tuple[str, ...]:
        """What a person's words for a thing may be in the world's spelling, most literal first: the words as
        typed; with its number in digits ("placemat one", "plate1", "placemat #2", "the fourth cup" → "cup 4");
        in the singular ("the plates"); a kind's everyday word ("fork" → silverware roll); without the
        container around it ("the oil bottle", "the jar of rice", "the fridge door"). Each is a candidate
        for a name or a kind; none is checked here."""
        out: list[str] = []

        def add(text: str) -> None:
            text = " ".join(text.split())
            if text and text not in out:
                out.append(text)

        add(name.lower())
        for text in list(out):
            add(_digits(text))
        for text in list(out):
            words = text.split(" ")
            if len(words[-1]) > 3 and words[-1].endswith("s") and not words[-1].endswith("ss"):
                add(" ".join(words[:-1] + [words[-1][:-2] if words[-1].endswith("es") and
                                           words[-1][:-2] + "es" == words[-1] and words[-1][-3] in "sxh"
                                           else words[-1][:-1]]))
        names = self._by_lower
        for text in list(out):
            head, _, number = text.rpartition(" ")
            kind = KIND_SYNONYMS.get(text)
            if kind is not None and text not in names and self.kind_of(kind):
                add(kind)
            elif number.isdigit() and head:  # "fork 2", "mat 1", "silverware 3": the kind's name with that number
                kind = KIND_SYNONYMS.get(head, head)
                numbered = [n for n in self.kind_of(kind) if n.endswith(" " + number)]
                lettered = sorted(self.kind_of(kind))
                if not numbered and lettered and all(re.fullmatch(r".* [a-z]", n.lower()) for n in lettered) \
                        and 1 <= int(number) <= len(lettered):  # "the first bin", "bin 2": bins A and B
                    numbered = [lettered[int(number) - 1]]
                if len(numbered) == 1:
                    add(numbered[0].lower())
        for text in list(out):
            words = text.split(" ")
            if words[-1] in ("one", "ones") and len(words) > 1:  # "the red one", "the green ones"
                add(" ".join(words[:-1]))
            if len(words) == 2 and f"{words[1]} {words[0]}" in names:  # "the A bin": bin A
                add(f"{words[1]} {words[0]}")
            side = re.fullmatch(r"(.+?) (?:on|at|to) the (?:far |very )?(left|right)(?: hand)?(?: side)?(?: one)?(?: end)?",
                                text)
            if side:  # "the bin on the left": the left bin
                add(f"{side.group(2)} {side.group(1)}")
        words_of_names = self._name_words
        for text in list(out):
            first, _, rest = text.partition(" ")
            if re.search(r"[a-z]", rest) and first not in words_of_names and first not in SIZE_WORDS \
                    and first not in SIDE_WORDS and first.split("-")[0] not in SIDE_WORDS \
                    and not self.is_colour(first) and self._typo(first) is None:
                add(rest)  # "the wooden spoon": a word no name has, before one that is (not a colour or a typo
                # of a name's word: "the teal box", "the turqoise box" are no box in focus)
        for text in list(out):
            for word in CONTAINER_WORDS:
                if text.startswith(word + " of "):
                    add(_bare(text[len(word) + 4:]))
                elif text.endswith(" " + word):
                    add(text[: -len(word) - 1])
        for text in list(out):
            for plural in (text + "s", text + "es"):  # "the mushroom", "a shallot": the world names them plural
                if plural in names:
                    add(plural)
        return tuple(out)

    def _everyday(self, name: str) -> str:
        """What a newcomer calls a thing, in the world's spelling: an everyday word ("fridge") or the last
        words of exactly one name ("table" when the world has one table, "dining table"). Ambiguous or
        unknown words stay as typed, so the caller's error lists the valid names."""
        names = self._by_lower
        low = " ".join(name.lower().split())
        synonym = NAME_SYNONYMS.get(low)
        if synonym is not None and synonym in names:
            return names[synonym]
        tail = [n for key, n in names.items() if key.endswith(" " + low)]
        if len(tail) == 1:
            return tail[0]
        head = [n for key, n in names.items() if key.startswith(low + " ")]  # "parmesan", "chicken"
        return head[0] if len(head) == 1 and not tail else name


@functools.lru_cache(maxsize=64)
def _verb_candidates(allowed: tuple[str, ...]) -> tuple[tuple[str, int], ...]:
    """Every verb spelling a world accepts, longest first, with its number of words."""
    return tuple((c, len(c.split(" "))) for c in sorted(set(VERBS) | set(VERB_SYNONYMS) | set(allowed),
                                                        key=lambda v: -len(v)))


@functools.lru_cache(maxsize=64)
def _verbs_by_words(allowed: tuple[str, ...]) -> tuple[tuple[int, frozenset[str]], ...]:
    """The same spellings grouped by their number of words, most words first: a text's first n words
    are joined once per n, not once per spelling (on every instruction's critical path)."""
    counts = sorted({n for _, n in _verb_candidates(allowed)}, reverse=True)
    return tuple((n, frozenset(c for c, k in _verb_candidates(allowed) if k == n)) for n in counts)


def _split_verb(text: str, allowed: tuple[str, ...]) -> tuple[str, str]:
    words = text.split(" ")
    # longest first, as _verb_candidates orders them: a prefix of more words is the longer spelling
    for n, spellings in _verbs_by_words(tuple(allowed)):
        cand = " ".join(words[:n])
        if len(words) >= n and cand in spellings:
            verb = VERB_SYNONYMS.get(cand, cand)
            if verb not in allowed:
                raise LanguageError(
                    f"the verb '{verb}' is not used in this world; valid verbs: {', '.join(allowed)}")
            return verb, " ".join(words[n:])
    first = " ".join(words[:2])
    close = difflib.get_close_matches(first, list(allowed), n=3, cutoff=0.4)
    close += [v for v in difflib.get_close_matches(words[0], list(allowed), n=3, cutoff=0.4) if v not in close]
    hint = f" Did you mean {' or '.join(repr(c) for c in close)}?" if close else ""
    raise LanguageError(
        f"unknown verb in '{text}'.{hint} Valid verbs: {', '.join(allowed)}", close)


def normalise(text: str) -> str:
    return re.sub(r"\s+", " ", text.strip()).lower()


def parse_amount(text: str) -> str:
    """Canonical amount text, or a LanguageError listing valid amounts."""
    t = normalise(text)
    if t == "all":
        return "all"
    m = _AMOUNT_RE.match(t)
    if not m:
        raise LanguageError(f"invalid amount '{text}'; valid amounts: {VALID_AMOUNTS_TEXT}")
    num, den, whole, unit = m.groups()
    if num is not None:
        if int(den) == 0:
            raise LanguageError(f"invalid amount '{text}': zero denominator; valid amounts: {VALID_AMOUNTS_TEXT}")
        return f"{int(num)}/{int(den)} {_UNITS[unit]}"
    return f"{_FRACTIONS.get(_num(whole), _num(whole))} {_UNITS[unit]}"


#: decimals a person types for the fractions recipes use: one canonical text per amount
_FRACTIONS = {"0.5": "1/2", ".5": "1/2", "0.25": "1/4", ".25": "1/4", "0.75": "3/4", ".75": "3/4"}


def amount_value(amount: str) -> tuple[float, str] | None:
    """('2 tbsp') → (2.0, 'tbsp'); 'all' → None."""
    if amount == "all":
        return None
    qty, unit = amount.split(" ")
    if "/" in qty:
        a, b = qty.split("/")
        return int(a) / int(b), unit
    return float(qty), unit


_DURATION_SUM = re.compile(r"^(?:for )?(\d+) ?(?:mins?|minutes?),? (?:and )?(\d+) ?(?:s|secs?|seconds?)\.?$")


def parse_duration(text: str) -> str:
    both = _DURATION_SUM.match(normalise(text))
    if both:  # wait 1 min 30 s: one duration
        seconds = int(both.group(1)) * 60 + int(both.group(2))
        return f"{seconds // 60} min" if seconds % 60 == 0 else f"{seconds} s"
    m = _DURATION_RE.match(normalise(text))
    if not m:
        raise LanguageError(f"invalid duration '{text}'; valid durations: {VALID_DURATIONS_TEXT}")
    return f"{_num(m.group(1))} {_UNITS[m.group(2)]}"


def duration_seconds(amount: str) -> float:
    qty, unit = amount.split(" ")
    return float(qty) * (60.0 if unit == "min" else 1.0)


def _num(text: str) -> str:
    value = float(text)
    return str(int(value)) if value.is_integer() else text


_TRAILING = re.compile(r"[\s.!?,;:]+$")
_PLEASE = re.compile(r"^(?:please|now|then|and|ok|okay|alright|all right|next|so|robot|great|good|"
                     r"(?:hi|hello|hey|hiya|good morning|good afternoon)(?: there| robot| pr2)?|"
                     r"first|firstly|first of all|to start|to begin|to start with|"
                     r"(?:could|can|would|will) you(?: please)?|i (?:want|need|would like|'d like) you to|"
                     r"(?:and )?after that|afterwards|finally|lastly|(?:and )?now),?\s+|"
                     r",?\s+(?:please|too|as well|also|again|for me|thanks|thank you|thx|gently|carefully|slowly|quickly)$")
#: quotation marks around a word ("bin \"A\"", ‘the cup’): they do not matter
_QUOTES = re.compile(r"[\"“”‘’`]|(?<![a-z])'|'(?![a-z])")
#: phrasal orders → the canonical order (pattern on tidied text, replacement)
_REPHRASE: tuple[tuple[re.Pattern[str], str], ...] = tuple((re.compile(a), b) for a, b in (
    (r"^pick (?!up\b)(.+?) up\b(.*)$", r"pick up \1\2"),  # pick the cup up (with …)
    (r"^pick (?!up\b)(?=\S)", r"pick up "),  # pick the blue box (the 'up' left out)
    (r"^(?:take|get|lift|pick up|grab|pick) out (.+?)(?: (?:of|from) \S.*)?$", r"pick up \1"),  # take out the box
    (r"^(pick up|take|get|lift|grab|grasp) (.+?) (?:out of|out from|from|off of|off) (?:the |a |your )?\S.*$",
     r"\1 \2"),  # pick up the red box from bin A: where it is does not change which it is
    (r"^remove (.+?)(?: (?:from|out of|off) \S.*)?$", r"pick up \1"),  # remove the red box from bin A
    (r"^give (.+?) (?:a |another |one more )?(?:good |quick )?stir$", r"stir \1"),  # give it a stir
    (r"^(?:let (?:it|them|that|the \S+(?: \S+)?) )?(?:cook|simmer|boil|rest|sit|heat)(?: up)?(?: for)? (\d.*|an? .*)$",
     r"wait \1"),  # let it cook for 5 minutes
    (r"^(stir|chop)$", r"\1 it"),  # "stir": what was named last (the pan just moved to)
    (r"^put back (.+)$", r"put \1"),  # put back the oil on the shelf
    (r"^put (.+?) back( (?:on|onto|in|into|inside|on top of|down)\b.*)?$", r"put \1\2"),  # put the oil back on …
    (r"^(?:turn|switch) (?!on\b|off\b)(.+?) (on|off)$", r"turn \2 \1"),  # turn the stove on
    (r"^drop ((?:(?! (?:on|in|onto|into|inside)(?: |$)).)+?)(?: down)?$", r"put \1 down"),  # drop the cup
    (r"^pour " + _AMOUNT_TAIL + r" (?:of )?(.+?) (?:into|in) (.+)$", r"pour \2 into \3 \1"),
    (r"^pour (everything|it all|all of it|them all) (into|in|onto) (.+)$", r"pour \1 \2 \3 all"),
    (r"^pour " + _AMOUNT_TAIL + r" (into|in|onto) (.+)$", r"pour it \2 \3 \1"),  # pour 1 cup into the pan (held)
    # pour in 2 tbsp (the robot at the pan, holding the oil): what it holds into the thing named last
    (r"^pour (?:it |some |them )?(?:in |out |in there |into it |in it )?" + _AMOUNT_TAIL
     + r"(?: in| in there| in it| into it)?$", r"pour it all into it \1"),
))


_UNIT_WORD = r"(?:cups?|tbsps?|tbs|tablespoons?|mins?|minutes?|secs?|seconds?|s)\b(?! \d)"  # not "a cup 1" (a name)
#: amounts and durations in words → in numbers (only in pour, add and wait sentences: "a cup" is a cup
#: to pick up elsewhere)
_AMOUNT_WORDS: tuple[tuple[re.Pattern[str], str], ...] = tuple((re.compile(a), b) for a, b in (
    (r"^(pour|add) (\d+) (\d+)/(\d+) (" + _UNIT_WORD + ")",  # pour 1 1/2 cups (first: "bowl 3 1/2 cup" is bowl 3)
     lambda m: f"{m.group(1)} {int(m.group(2)) + int(m.group(3)) / max(int(m.group(4)), 1):g} {m.group(5)}"),
    (r"\b(?:one and a half|an? (?:cup|tbsp|tablespoon) and a half)\b ?(" + _UNIT_WORD + r")?", r"1.5 \1"),
    (r"\bhalf (?:a |an |of a |of an )?(" + _UNIT_WORD + ")", r"1/2 \1"),
    (r"\b(?:a|one) half(?: of a| a)? (" + _UNIT_WORD + ")", r"1/2 \1"),
    (r"\b(?:a |one )?quarter(?: of a| a)? (" + _UNIT_WORD + ")", r"1/4 \1"),
    (r"\bthree[ -]quarters?(?: of a| a)? (" + _UNIT_WORD + ")", r"3/4 \1"),
    (r"\b(?:a|an|one) (" + _UNIT_WORD + ")", r"1 \1"),
    (r"\b(" + "|".join(NUMBER_WORDS) + r") (" + _UNIT_WORD + ")", lambda m: f"{NUMBER_WORDS[m.group(1)]} {m.group(2)}"),
    (r"\b(\d+) (?:and )?(?:a )?half (" + _UNIT_WORD + ")", lambda m: f"{int(m.group(1))}.5 {m.group(2)}"),
    (r"\b(\d+(?:\.\d+)?|\d+/\d+) (?:more |extra |additional )(" + _UNIT_WORD + ")", r"\1 \2"),
))
#: what a person says to add to a pan ("add two cups of rice to the pan") → a pour
_ADD = re.compile(r"^add (.+?) (?:to|into|in) (.+)$")


def _amounts_in_words(t: str) -> str:
    """A pour, add or wait sentence with its amount in numbers ("pour two cups of rice", "wait a minute")."""
    if not re.match(r"^(?:pour|add|wait)\b", t):
        return t
    for pattern, replacement in _AMOUNT_WORDS:
        t = pattern.sub(replacement, t)
    m = _ADD.match(t)
    if m:  # add (2 cups of) rice to the pan
        t = f"pour {m.group(1)} into {m.group(2)}"
    return t


def tidy(text: str) -> str:
    """Case, runs of spaces, trailing punctuation and a polite 'please' do not matter."""
    t = normalise(_QUOTES.sub("", text))
    for _ in range(4):
        before, t = t, _TRAILING.sub("", _PLEASE.sub("", t)).strip()
        if t == before:
            break
    return t


#: what a person types to take back the previous instruction (tidied: "Undo.", "undo please", "can you
#: undo that?"); a bare "oops" is not one (it may be about a typo), it is refused naming 'undo'
_UNDO = re.compile(r"^(?:(?:oops|whoops|sorry),? )?(?:undo|take (?:that|it) back|scratch that|cancel that|revert|go back)"
                   r"(?: (?:that|it|this|the last (?:one|step|move|instruction|command)|last step|one step))?$")


def is_undo(text: str) -> bool:
    """Whether `text` asks to undo the previous instruction (the Undo button's `undo`, however typed)."""
    return bool(_UNDO.match(tidy(text)))


def _digits(text: str) -> str:
    """A name's number in digits: "placemat one", "plate1", "placemat #2", "plate no. 3", "the fourth cup"."""
    words = text.split(" ")
    if len(words) > 1 and words[-1] in NUMBER_WORDS:  # placemat one
        words[-1] = str(NUMBER_WORDS[words[-1]])
    text = _NUMBER_MARK.sub(r"\1", " ".join(words))
    text = re.sub(r"\b([a-z]+)(\d+)\b", r"\1 \2", text)  # plate1
    words = text.split(" ")
    if len(words) > 1 and (words[0] in ORDINALS or re.fullmatch(r"\d+(?:st|nd|rd|th)", words[0])):
        number = ORDINALS.get(words[0]) or int(re.sub(r"\D", "", words[0]))  # the fourth cup, the 2nd plate
        words = words[1:] + [str(number)]
    return " ".join(words)


def _bare(name: str) -> str:
    """A name slot without a leading article (`the blue disk` → `blue disk`)."""
    words = name.split(" ")
    while len(words) > 1 and words[0] in ARTICLES:
        words = words[1:]
    return " ".join(words)


def _read(text: str, lex: Lexicon) -> tuple[str, str]:
    """(verb, the rest) of an instruction's text: the wording's part of parsing, which depends on the
    text and the world's lexicon only, so it is done once per distinct text (instructors repeat
    themselves: 'move to the left peg' comes back all session long). What the rest names is resolved
    per call (pronouns and focus change)."""
    hit = lex._reads.get(text)
    if hit is not None:
        return hit
    t = tidy(text)
    if not t:
        raise LanguageError(f"'{text}' is not an instruction; an instruction starts with a verb: " + ", ".join(VERBS))
    t = _amounts_in_words(t)
    for pattern, replacement in _REPHRASE:
        t = pattern.sub(replacement, t)
    if re.match(r"^(?:undo|oops|whoops|take (?:that|it) back|revert|cancel that|scratch that)\b", t):  # what is_undo does not take ("oops", "undo the last two"): name the word that is
        raise LanguageError(f"'{text}': to take back the previous instruction, send just 'undo' (the Undo button)",
                            ["undo"])
    t = _going_to_get(text, t, lex)
    _one_at_a_time(text, t, lex)
    _moving_a_thing(text, t, lex)
    if re.match(r"^add\b", t):  # "add the rice", "add salt": where to is not said (an add with it is a pour by now)
        raise LanguageError(f"'{text}' does not say where to add it: say 'add X to Y' (e.g. 'add the rice to the"
                            f" sauce pan'), which the robot does as 'pour X into Y all'")
    try:
        hit = _split_verb(t, lex.verbs)
    except LanguageError:
        _no_verb(text, t, lex)
        raise
    if len(lex._reads) >= 1024:  # a bound, not a policy: a long-lived daemon's vocabulary is far smaller
        lex._reads.clear()
    lex._reads[text] = hit
    return hit


def parse(text: str, lexicon: Lexicon | None = None, *, it: str | None = None, it_object: str | None = None,
          it_fixture: str | None = None, holding: tuple[str, ...] = (),
          focus: Callable[[], tuple[tuple[str, ...], ...]] | tuple[tuple[str, ...], ...] = (),
          uncovered: Callable[[], tuple[str, ...]] | None = None,
          came_from: Callable[[str], tuple[str, str] | None] | None = None,
          it_into: str | None = None,
          lateral: Callable[[], Iterable[tuple[str, float]]] | None = None,
          used: tuple[str, ...] | None = None) -> Instruction:
    """Read one instruction. Raises LanguageError with what was wrong and what would be valid.

    A pronoun (PRONOUNS) in a name slot stands for what the instructor named last (the caller keeps
    that): `it` (anything: "move to the stove", "turn it on"); in a slot for a movable object,
    `it_object`, the movable object named last ("pick up the pan", "move to the stove", "put it on
    the stove"), else what the robot holds if that is one object (`holding`); for a verb that works a
    fixture (turn on/off, open, close), `it_fixture`, the fixture named last ("put the pan on the
    stove", "turn it on"). With none of them a pronoun is refused, asking for the name.

    `focus`: tiers of names in the instructor's attention, nearest first (what the robot holds, what
    was named last, what lies in reach), or a function giving them, called only for such a word (reach
    reads the world: not on every instruction's critical path). A word that names several things ("the plate" with six
    plates) means the one of them in the first tier that holds exactly one; otherwise it is refused,
    listing them.

    `uncovered`: a function giving the movable things with nothing on them (and not held), called only
    for "the top disk", "the disk on top", "the top one": of the kind, the one with nothing on it
    (when several stacks have a top, the one in focus).

    `it_into`: what was last poured or put into, stirred or moved to: "stir it" after "pour the oil into
    the pan" is the pan, not the oil.

    `lateral`: a function giving (movable thing, metres left of the robot's home) where each lies now,
    called only for a side word before a kind of movable thing ("the leftmost box", "the box on the
    right"): the one furthest to that side.

    `used`: the movable things last worked on (picked up, put, poured), what "another cup" in a slot for a
    movable thing is not; a thing only gone to ("move to cup 3", "pick up another cup") is not used, so it
    may be the other one. None: the things named last stand for it.

    `came_from(name)`: (relation, place) where the robot picked `name` up, or None; "put the oil back"
    (or "put it back where it was") puts it there. Without it, a "back" with no place is refused
    asking for the place."""
    if not isinstance(text, str) or not text.strip():
        raise LanguageError("empty instruction; an instruction starts with a verb: " + ", ".join(VERBS))
    lex = lexicon or Lexicon()
    verb, rest = _read(text, lex)

    def obj(name: str, role: str = "object", movable: bool = False) -> str:
        if not name:
            raise LanguageError(f"'{verb}' needs {('an ' if role[0] in 'aeiou' else 'a ')}{role}: e.g. {_example(verb, lex)}")
        pool = lex.objects if movable else lex.names
        if name.lower() in PRONOUNS and name.lower() not in lex.lower_names():
            if movable and (name.lower() in ("everything", "it all", "all of it") or role == "source") \
                    and len(holding) == 1:
                meant = holding[0]  # "pour everything into the bowl": what the robot holds
            elif movable:
                meant = it_object or (holding[0] if len(holding) == 1 else None)
            elif verb == "stir" and it_into is not None:
                meant = it_into
            elif verb == "chop" and it_object is not None:
                meant = it_object  # "put the mushrooms on the cutting board", "chop them": the food, not the board
            else:
                meant = (it_fixture or it) if verb in FIXTURE_VERBS else it
            if meant is None:
                raise LanguageError(f"'{name}' stands for the {'object' if movable else 'thing'} named last, and"
                                    f" none was named yet; say which {role}: e.g. {_example(verb, lex)}")
            name = meant
        if not pool or name.lower() not in lex.lower_names(movable):
            indefinite = name.lower().split(" ", 1)[0] in INDEFINITE
            # "another cup", "the other bin": not the one just used
            others = ((it, it_object, it_fixture) if used is None or not movable else used) \
                if re.match(r"(?:another|(?:the |that )?other) ", name.lower()) else ()
            if others and name.lower() not in lex.lower_names():
                name = re.sub(r"^(?:the |that )?other ", "", name, flags=re.I)  # "the other fork": a fork, not that one
                if name.lower() in ("one", "ones") or name.lower().endswith((" one", " ones")):
                    last = next((n for n in others if n in pool), None)  # "the other one": of the kind just used
                    words = last.split(" ") if last is not None else []
                    kind = next((k for k in [" ".join(words[i:]) for i in range(1, len(words))]
                                 + [" ".join(words[:i]) for i in range(len(words) - 1, 0, -1)]
                                 if not k.split(" ")[-1].isdigit() and last in lex.kind_of(k, movable)
                                 and len(lex.kind_of(k, movable)) > 1), None)
                    if kind is not None:
                        name = re.sub(r"\bones?$", kind, name)
            several = re.match(r"^(?:both(?: of)?(?: the)?|all(?: of)?(?: the)?|(?:the )?(?:"
                               + "|".join(w for w in NUMBER_WORDS if NUMBER_WORDS[w] > 1) + r"|[2-9]|\d\d+))"
                               r" (\S.*?s)$", name.lower())
            if pool and movable and several and name.lower() not in lex.lower_names():
                one = next((k for sp in lex.spellings(several.group(1)) for k in lex.kind_of(sp, True)), None)
                if one is not None:  # "pick up two cups", "put both plates on the table": one per instruction
                    kind = re.sub(r" \d+$", "", one)
                    example = f"'{verb} {one}'" if verb == "pick up" else f"'{one}'"
                    each = f", or '{verb} a {kind}' once for each" if verb == "pick up" and kind != one else ""
                    raise LanguageError(f"'{name}' is several things; the robot takes one per instruction: say which,"
                                        f" e.g. {example}{each}", [one])
            name = _bare(name)  # the scenario's own name wins over dropping an article
            if name.lower() in SIZE_WORDS and name.lower() not in lex.lower_names():
                name = f"{name} one"  # "pick up the smallest": the smallest one
            top = _TOP.match(name.lower()) if uncovered is not None else None
            if pool and top and name.lower() not in lex.lower_names():
                meant = _on_top(lex, top.group(1) or top.group(2), name, role, focus, uncovered,
                                held=holding if verb == "put" and role == "object" else ())
                if meant is not None:
                    return meant
            if pool and name.lower() not in lex.lower_names():
                room = lex._rooms.get(name.lower()) if not others else None  # "the other kitchen": of two kitchen things
                if room is not None:
                    raise LanguageError(f"'{name}' is a room, not a place to {verb} by itself; name something in it:"
                                        f" {', '.join(room)} (e.g. '{verb} {room[0]}')", list(room))
                for spelled in lex.spellings(name):
                    if spelled in lex.lower_names() or lex._everyday(spelled) != spelled:
                        return lex.canonical(spelled, role, movable=movable)
                    meant = _one_of_a_kind(lex, spelled, role, movable, focus, holding, lateral=lateral,
                                           any_one=indefinite, skip_held=verb == "pick up", said=name, others=others)
                    if meant is not None:
                        return meant
        return lex.canonical(name, role, movable=movable)

    if verb == "done":
        if rest:
            raise LanguageError(f"'done' takes nothing after it, got '{rest}'")
        return Instruction("done")
    if verb == "move to":
        return Instruction("move to", obj(rest, "place or object"))
    if verb == "pick up":
        gripper = None
        m = re.match(r"^(.*) (?:with|using|in) (?:the |your |its |my )?(left|right)(?: gripper| hand| arm)?$", rest)
        if m:
            rest, gripper = m.group(1), f"{m.group(2)} gripper"
        elif " with " in rest:
            raise LanguageError(f"unknown gripper in '{text}'; valid: with {' | with '.join(GRIPPERS)}")
        return Instruction("pick up", obj(rest, "object", movable=True), gripper=gripper)
    if verb == "put":
        down_first = rest.startswith("down ")  # put down the cup [on the table] (Figure 5.3's wording)
        if down_first:
            rest = rest[len("down "):]
        m = _split_relation(rest, tuple(RELATION_SYNONYMS))
        if m is None and (down_first or rest.endswith(" down")):
            return Instruction("put", obj(rest if down_first else rest[: -len(" down")], "object", movable=True), "down")
        if m is not None and m[0].endswith(" down"):  # put X down on Y (the seed's `put newspaper down in trash`)
            m = (m[0][: -len(" down")], m[1], m[2])
        sideless = min(((f" {rest} ".find(f" {w} "), w) for w in SIDELESS if f" {w} " in f" {rest} "), default=None)
        if sideless is not None and (m is None or sideless[0] - 1 <= len(m[0])):  # "in front of" is no "in"
            raise LanguageError(
                f"'{sideless[1]}' does not say which side or on what; say 'left of' or 'right of' (or on, in, down):"
                f" put X left of Y, put X right of Y, put X on Y, put X in Y, put X down; got '{text}'")
        # "put the wine back" (its "back" already dropped: rest is the thing), "... back where it was"
        back = None if m is not None else rest if tidy(text).endswith(" back") else \
            (b.group(1) if (b := _BACK.fullmatch(rest)) else None)
        if m is not None and re.fullmatch(r"(?:its|their|the same) (?:place|spot|home)", m[2]):
            back, m = m[0], None  # "put the rice back in its place" (its "back" dropped by then)
        if back is not None:  # where it was is not said
            said = _bare(back)
            thing = obj(said, "object", movable=True) if came_from is not None else said
            place = came_from(thing) if came_from is not None else None
            if place is not None:
                return Instruction("put", thing, place[0], place[1])
            the = "" if said.lower() in PRONOUNS else "the "
            why = (f"the robot has not picked up {thing} in this session, so it does not know where it was; "
                   if came_from is not None else "")
            raise LanguageError(f"'{text}': {why}'put ... back' needs where: put {said} on Y, put {said} in Y or put"
                                f" {said} down (e.g. 'put {the}{said} back on the table')")
        dangling = next((w for w in _RELATIONS_LONGEST_FIRST if rest.endswith(" " + w)), None)
        if dangling is not None and m is not None and m[2].lower() in lex.lower_names():
            dangling = None  # a name that ends in a relation word (were a world to have one)
        if m is None or dangling is not None:
            if dangling is not None:  # "drop it in", "put the cup on (top of)": the place left unsaid
                said = _bare(rest[: -len(dangling) - 1])
                try:
                    thing = obj(said, "object", movable=True)
                except LanguageError:
                    thing = said
                rel = RELATION_SYNONYMS[dangling]
                if rel == "in" and not lex.insides:
                    rel = "on"  # nothing here takes things in (pegs): what is on
                places = sorted(lex.insides) if rel == "in" else sorted(n for n in lex.fixtures if n not in lex.insides)
                examples = [f"put {thing} {rel} {p}" for p in places[:3]]
                raise LanguageError(f"'{text}' says '{dangling}' but not {dangling} what; name the place: put {thing} {rel} Y"
                                    + (f", e.g. '{examples[0]}'" if examples else ""), examples)
            try:
                fixed = obj(_bare(rest), "object") if rest and lex.names else None
            except LanguageError:
                fixed = None
            if fixed is not None and fixed in lex.fixtures:  # "set the table": the task, not a thing to put
                thing = sorted(lex.objects)[0] if lex.objects else "X"
                raise LanguageError(f"'{text}': {fixed} is no thing to put (it stays where it is); the robot is taught a"
                                    f" task one step at a time, each moving one thing, e.g. 'pick up {thing}', then"
                                    f" 'put {thing} on {fixed}'", [f"pick up {thing}"])
            raise LanguageError(
                f"'put' needs a relation: put X on Y, put X in Y, put X down, put X left of Y, put X right of Y;"
                f" got '{text}'")
        x, rel, y = m
        rel = RELATION_SYNONYMS[rel]
        return Instruction("put", obj(x, "object", movable=True), rel, obj(y, "reference"))
    if verb == "pour":
        held_in = re.match(r"^(.+?) (?:from|out of) (?:the |your |a )?(.+?) ((?:into|in|onto) .+)$", rest)
        if held_in and lex.names:  # "pour the mushrooms from the pan into the bowl": the pan is what is poured
            try:
                rest = f"{obj(held_in.group(2), 'source', movable=True)} {held_in.group(3)}"
            except LanguageError:  # "pour the oil out of the bottle into the pan": the bottle is the oil's
                rest = f"{held_in.group(1)} {held_in.group(3)}"
        m = re.match(r"^(.+?) (?:into|in|onto) (.+?) " + _AMOUNT_TAIL + "$", rest)
        if not m:
            m2 = re.match(r"^(.+?) (?:into|in|onto) (.+)$", rest)
            if m2 and lex.names and m2.group(2) not in lex.lower_names():
                # the reference is known except for a trailing amount that did not parse
                for name in sorted(lex.names, key=len, reverse=True):
                    if m2.group(2).startswith(name.lower() + " "):
                        parse_amount(m2.group(2)[len(name) + 1:])
            if m2:  # no amount said: all of it ("pour the mushrooms into the pan"), as the canonical text shows
                return Instruction("pour", obj(m2.group(1), "source", movable=True), "into", obj(m2.group(2), "target"),
                                   "all")
            raise LanguageError(f"'pour' needs: pour X into Y AMOUNT with AMOUNT {VALID_AMOUNTS_TEXT}; got '{text}'")
        return Instruction("pour", obj(m.group(1), "source", movable=True), "into",
                           obj(m.group(2), "target"), parse_amount(m.group(3)))
    if verb == "wait":
        return Instruction("wait", amount=parse_duration(rest))
    if verb in ("stir", "chop") and re.search(r" for \d", rest):  # "stir it for 2 minutes": two instructions
        thing, duration = re.split(r" for (?=\d)", rest, maxsplit=1)
        raise LanguageError(f"'{verb}' takes no time of its own; send '{verb} {thing}', then 'wait {duration}'")
    if verb in ("stir", "chop"):  # "chop the mushrooms with the knife", "cut the shallots into small pieces"
        rest = re.sub(r" (?:with|using) (?:the |a |your )?(?:knife|spoon|wooden spoon)$| (?:into|in) (?:small |little |"
                      r"tiny |thin |fine )?(?:pieces|bits|slices|chunks|cubes)$| (?:up|finely|well|thoroughly)$", "", rest)
        return Instruction(verb, obj(rest, "object"))
    if verb in ("turn on", "turn off", "open", "close"):
        return Instruction(verb, obj(rest, "object"))
    # a verb a domain added (its skill binds at most an object): `VERB` or `VERB OBJECT`
    return Instruction(verb, obj(rest, "object")) if rest else Instruction(verb)


def _one_at_a_time(text: str, t: str, lex: Lexicon) -> None:
    """Refuse two instructions in one sentence ("take the disk and put it on the peg"), saying how to
    send them: each is one step the robot carries out and the instructor sees acknowledged."""
    if " and " not in t and " then " not in t:
        return
    joined = [(t.find(n), t.find(n) + len(n)) for n in lex.lower_names() if re.search(r"\b(?:and|then)\b", n) and n in t]
    for m in re.finditer(r",? (?:and then|and|then) ", t):
        if any(a <= m.start() and m.end() <= b for a, b in joined):
            continue  # inside a name ("salt and pepper", were a world to have one)
        first, second = t[:m.start()], t[m.end():]
        said_second = second
        for pattern, replacement in _REPHRASE:  # "... and turn it on": the second in the canonical order
            said_second = pattern.sub(replacement, said_second)
        if any(s == c or s.startswith(c + " ") for c, _ in _verb_candidates(tuple(lex.verbs))
               for s in (second, said_second)):
            raise LanguageError(f"'{text}' is two instructions; send one at a time: '{first}', then '{second}'")
        said = next((c for c, _ in _verb_candidates(tuple(lex.verbs)) if first.startswith(c + " ")), None)
        verb = VERB_SYNONYMS.get(said, said) if said else None
        where = _split_relation(second, tuple(RELATION_SYNONYMS)) if verb == "put" else None
        if where is not None and lex.names:  # "put the red box and the green box in bin A"
            rel = where[1]
            raise LanguageError(f"'{text}' names two things; the robot puts one per instruction: send"
                                f" '{first} {rel} {where[2]}', then '{said} {where[0]} {rel} {where[2]}'")
        if verb in ("pick up", "move to") and lex.names:  # "get a cup and a fork": two things, one at a time
            raise LanguageError(f"'{text}' names two things; the robot takes one per instruction: send '{first}',"
                                f" then '{said} {second}'")


def _no_verb(text: str, t: str, lex: Lexicon) -> None:
    """Refuse a sentence that only names a thing ("the turquoise box", "now the plate") saying to add a verb."""
    first = _bare(t).split(" ")[0]
    if not lex.names or first not in lex._name_words and not lex.is_colour(first) and first not in SIZE_WORDS:
        return  # "stri sauce pan": a mistyped verb before a name, which the verb's refusal names
    for verb in ("pick up", "move to"):
        if verb in lex.verbs:
            try:
                thing = parse(f"{verb} {t}", lex).text[len(verb) + 1:]
            except LanguageError:
                continue
            examples = [f"'{v} {thing}'" for v in ("move to", "pick up") if v in lex.verbs
                        and (v == "move to" or thing in lex.objects)]
            raise LanguageError(f"'{text}' names {thing} but says nothing to do with it; start with a verb, e.g. "
                                f"{' or '.join(examples)} (valid verbs: {', '.join(lex.verbs)})",
                                [e.strip("'") for e in examples])


_MOVING = re.compile(r"^(?:move|bring|carry|take|transfer|shift|drag|slide|get|put away) (.+?) (?:over |back |across )?"
                     r"(?:to|into|onto|in to|on to|inside|towards|toward) (.+)$")


_GO_GET = re.compile(r"^(?:go|come|walk|run)(?: over)?(?: and| to)? (?:get|fetch|grab|take|pick up|bring) (.+)$")


def _going_to_get(text: str, t: str, lex: Lexicon) -> str:
    """"go get the olive oil", "go and grab the knife": in a world where the robot walks, that is a move and a pick
    up, refused spelling them out; where everything is in reach (box sorting) it is the pick up."""
    m = _GO_GET.match(t)
    if m is None or not lex.names:
        return t
    if "move to" not in lex.verbs:
        return f"pick up {m.group(1)}"
    try:
        x = parse(f"pick up {m.group(1)}", lex).obj
    except LanguageError:
        x = None
    what = x or f"the {_bare(m.group(1))}"
    steps = [f"move to {what}", f"pick up {what}"]
    raise LanguageError(f"'{text}' takes 2 instructions here; send them one at a time: "
                        + ", then ".join(f"'{s}'" for s in steps), steps)


def _moving_a_thing(text: str, t: str, lex: Lexicon) -> None:
    """Refuse "move the red box to bin A" ("bring the cup to placemat 1", "take it over to the table") spelling
    out the instructions it takes, one at a time: the robot carries a thing as a pick up and a put (with its
    moves where the world needs them); read as one, it was "the verb 'move to' is not used in this world"."""
    m = _MOVING.match(t)
    if m is None or not lex.names or "pick up" not in lex.verbs or "put" not in lex.verbs:
        return
    thing, place = m.group(1), m.group(2)
    if thing.split(" ")[0] in ("to", "over", "back", "up", "down"):
        return  # "move over to the table", "go back to": a move, not a thing
    said = _bare(thing)
    try:
        x = parse(f"pick up {thing}", lex).obj
    except LanguageError:
        if thing not in PRONOUNS and not any(lex.kind_of(sp, True) for sp in lex.spellings(said)):
            return  # not a thing of this world: the usual refusal says what is valid
        x = None  # "it", "the cup" (which one is for the instructor to say, or the focus to settle)
    try:
        y = parse(f"put {x or 'it'} on {place}", lex, it_object=x or next(iter(sorted(lex.objects)))).ref
    except LanguageError:
        return
    if y is None or y == x:
        return
    rel = "in" if y in lex.insides else "on"
    moves = "move to" in lex.verbs
    pronoun = thing in PRONOUNS
    what = x or (thing if pronoun else f"the {said}")
    steps = ([f"move to {what}"] if moves and not pronoun else []) \
        + [f"pick {what} up" if pronoun else f"pick up {what}"] + ([f"move to {y}"] if moves else []) \
        + [f"put {what} {rel} {y}"]
    raise LanguageError(f"'{text}' takes {len(steps)} instructions here; send them one at a time: "
                        + ", then ".join(f"'{s}'" for s in steps), steps)


def _one_of_a_kind(lex: Lexicon, name: str, role: str, movable: bool, focus, holding: tuple[str, ...],
                   any_one: bool = False, skip_held: bool = False, said: str | None = None,
                   others: tuple[str | None, ...] = (), lateral=None) -> str | None:
    """What a word that is no name means when it names a kind: by a size word ("the small disk"), else
    the one of the kind in focus ("the plate" held); None when it names no kind (the caller's
    `canonical` then says what is valid). A kind focus does not settle is refused, listing it.
    `any_one` (the instructor said "a cup"): the first of the kind in the nearest tier that has any;
    `skip_held` (picking up): what the robot already holds is not what it is asked to pick up."""
    sized = lex.by_size(name, exclude=holding if skip_held else (), movable=movable)
    if sized is not None:
        return sized
    sided = lex.by_side(name) if not movable else lex.by_side(name, lateral) if lateral is not None else None
    if sided is not None:
        return sided
    coloured = lex.by_colour(name, movable)
    if coloured is not None and len(coloured) == 1:
        return coloured[0]
    candidates = coloured or lex.kind_of(name, movable)
    if len(candidates) < 2:
        return None
    tiers = seen = (focus() if callable(focus) else focus) if focus else ()
    if skip_held or others:  # picking up: not what it holds; "another": not the one just used either
        tiers = tuple(tuple(n for n in tier if n not in (holding if skip_held else ()) and n not in others)
                      for tier in tiers)
    rest = [n for n in candidates if n not in others]
    if others and len(rest) == 1 and len(rest) < len(candidates):
        return rest[0]  # "the other bin" of two, one of them just used
    meant = _in_focus(candidates, tiers, any_one)
    if meant is not None:
        return meant
    if skip_held and tiers and not any(n in tier for tier in tiers for n in candidates):
        here = [n for n in candidates if any(n in tier for tier in (seen[0], seen[-1]))]  # in hand or in reach
        elsewhere = [n for n in candidates if n not in here]
        if here and elsewhere:  # "another plate" with only the one just taken in reach: not "none is here"
            held_here = [n for n in here if n in holding]
            used_here = [n for n in here if n not in holding]
            why = " and ".join(([f"the robot holds {' and '.join(held_here)}"] if held_here else [])
                               + ([f"{' and '.join(used_here)} {'was' if len(used_here) == 1 else 'were'} just used"]
                                  if used_here else []))
            raise LanguageError(f"{' and '.join(here)} {'is' if len(here) == 1 else 'are'} the only"
                                f" {name if len(here) == 1 else name + 's'} here: {why}; move to another first,"
                                f" e.g. 'move to {elsewhere[0]}'", elsewhere)
        raise LanguageError(f"none of {', '.join(candidates)} is in the robot's hands or within its reach here;"
                            f" move to one first, e.g. 'move to {candidates[0]}'", list(candidates))
    held = [n for n in candidates if n in holding]
    why = f" (the robot holds {' and '.join(held)})" if len(held) > 1 else ""
    word = f"'{name}'" if said is None or name in said.lower() else f"'{said}' (a {name} here)"
    raise LanguageError(f"{word} could be {', '.join(candidates)}{why}; say which {role}, e.g. '{candidates[0]}'",
                        list(candidates))


#: "X back", "X back where it was / where it came from / in its place / where you found it"
_BACK = re.compile(r"(.+?) back(?: (?:to )?(?:where (?:it|they|you) (?:was|were|came from|belongs?|belong|found"
                   r" (?:it|them)|got (?:it|them))|in (?:its|their) (?:place|spot)|to (?:its|their) (?:place|spot)))?")
#: "top disk", "topmost disk", "uppermost one", "disk on top", "one on top" (tidied, article dropped)
_TOP = re.compile(r"^(?:(?:very )?(?:top|topmost|top-most|uppermost|upper|highest) (.+)|(.+?) (?:on|at the) top"
                  r"(?: of the (?:stack|pile|tower))?)$")


def _on_top(lex: Lexicon, kind: str, said: str, role: str, focus, uncovered,
            held: tuple[str, ...] = ()) -> str | None:
    """The thing 'the top disk' names: of the kind ("one": anything movable), the one with nothing on
    it; of several such (two stacks), the one in reach, else the one in focus; else refused, listing them.
    `held` (putting): the one of the kind the robot holds, if one, is the top disk it took off.
    None when the words name no kind of movable thing ("the top shelf": the caller reads it as usual)."""
    members = tuple(sorted(lex.objects)) if kind in ("one", "thing", "object") else \
        next((k for sp in lex.spellings(kind) if (k := lex.kind_of(sp, movable=True))), ())
    if len(members) < 2:
        return None
    mine = [n for n in members if n in held]
    if len(mine) == 1:
        return mine[0]
    free = uncovered()
    tops = tuple(n for n in members if n in free)
    if len(tops) == 1:
        return tops[0]
    tiers = (focus() if callable(focus) else focus) if focus else ()
    # a word about the stack in front of the robot: what lies in reach (the last tier) comes first
    meant = _in_focus(tops, tiers[-1:] + tiers[:-1])
    if meant is not None:
        return meant
    if not tops:
        raise LanguageError(f"'{said}': no {kind} lies free on top of a stack (the robot holds them, or each has"
                            f" something on it); say which {role}, e.g. '{members[0]}'", list(members))
    raise LanguageError(f"'{said}' could be {', '.join(tops)} (each is on top of its stack); say which {role}, or"
                        f" move to the stack you mean first, e.g. 'move to {tops[0]}'", list(tops))


def _in_focus(candidates: tuple[str, ...], focus: tuple[tuple[str, ...], ...], any_one: bool = False) -> str | None:
    """The one candidate in the nearest focus tier that holds exactly one of them (any one: the first of
    the nearest tier holding some), else None."""
    if len(candidates) < 2:
        return None
    for tier in focus:
        hits = [n for n in candidates if n in tier]
        if len(hits) == 1 or hits and any_one:
            return hits[0]
        if hits:
            return None  # two of them in the same tier: only the instructor knows which
    return None


def _split_relation(rest: str, relations: tuple[str, ...]) -> tuple[str, str, str] | None:
    """Split 'X rel Y' at the first relation word that leaves both sides non-empty."""
    best: tuple[int, str] | None = None
    for rel in relations:
        idx = rest.find(f" {rel} ")
        if idx > 0 and (best is None or idx < best[0] or idx == best[0] and len(rel) > len(best[1])):
            best = (idx, rel)
    if best is None:
        return None
    idx, rel = best
    return rest[:idx], rel, rest[idx + len(rel) + 2:]


def _call_argument(text: str, lex: Lexicon) -> str:
    """A call argument is a world name or an amount (`fetch_pour(olive oil, sauce pan, 2 tbsp)`)."""
    try:
        return lex.canonical(text, "argument")
    except LanguageError:
        try:
            return parse_amount(text)
        except LanguageError:
            pass
        if _bare(text.lower()) != text.lower():  # fetch_put(the blue disk, the right peg)
            return lex.canonical(_bare(text.lower()), "argument")
        raise


def parse_option(text: str, lexicon: Lexicon | None = None) -> Instruction | SubtaskCall:
    """An instruction, or a subtask call `name(arg, arg)`."""
    m = CALL_RE.match(_TRAILING.sub("", text.strip()))
    if m:
        args = tuple(a.strip() for a in m.group(2).split(",") if a.strip())
        lex = lexicon or Lexicon()
        return SubtaskCall(m.group(1), tuple(_call_argument(a, lex) for a in args))
    return parse(text, lexicon)


def _example(verb: str, lex: Lexicon | None = None) -> str:
    """An instruction with `verb`, in this world's names where it has them ("put blue box in bin A", not a
    cup on a table in a world with neither)."""
    objects, fixtures = (sorted(lex.objects), sorted(lex.fixtures)) if lex is not None else ([], [])
    if verb == "move to" and fixtures:
        return f"move to {fixtures[0]}"
    if verb == "pick up" and objects:
        return f"pick up {objects[0]}"
    if verb == "put" and objects and fixtures:
        bins = sorted(n for n in lex.insides if n in lex.fixtures)
        return f"put {objects[0]} in {bins[0]}" if bins else f"put {objects[0]} on {fixtures[0]}"
    return {
        "move to": "move to table", "pick up": "pick up cup", "put": "put cup on table",
        "pour": "pour olive oil into sauce pan 2 tbsp", "stir": "stir sauce pan",
        "chop": "chop mushrooms", "turn on": "turn on stove", "turn off": "turn off stove",
        "open": "open refrigerator", "close": "close refrigerator",
    }.get(verb, verb)


def canonical_text(text: str, lexicon: Lexicon | None = None) -> str:
    return parse(text, lexicon).text
