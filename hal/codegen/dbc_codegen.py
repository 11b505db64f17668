#!/usr/bin/env python3
"""dbc_codegen.py: the bus protocol's DBC turned into a C++ codec, a bus-load table and doc tables.

The DBC (hal/excavator.dbc) is the single source of truth. This script, standard library only,
is run by CMake at build time (hal/protocol/CMakeLists.txt) and

  --header OUT.hpp      writes the C++ codec: per message a struct of physical values (unit in
                        each member's name), its constants (ID, DLC, cycle time, E2E data ID,
                        signal table), pack(msg, counter) -> PackedFrame and
                        unpack<Msg>(bytes) -> Unpacked<Msg>; the API is summarised at the top
                        of the header, the arithmetic lives in hal/protocol/codec_support.hpp.
  --namespace NS        the C++ namespace of that header (default hal::protocol).
  --bus-load            prints the worst-case bus load of 1 Mbit/s classical CAN implied by the
                        DLCs and GenMsgCycleTime (real-time mode, and lockstep mode with SYNC);
                        --max-load-percent P fails (exit 1) if real-time mode exceeds P.
  --check-doc DOC.md    fails (exit 1) if the generated sections of DOC.md differ from what the
                        DBC implies, or a fault code has no row in its reaction table;
  --update-doc DOC.md   rewrites those sections.

It refuses (exit 2, "file:line: error: ...") every DBC feature the codec does not implement
rather than generating something subtly different: extended or wider than 11-bit IDs, CAN FD
lengths, multiplexing, float signals, environment variables, limits off the scale grid or
wider than the field, overlapping signals, frames without the E2E header, and so on; and,
the same way, any input it cannot turn into a header that compiles: bytes that are not UTF-8,
numbers beyond 40 digits or 1e+-300, attributes of the wrong type or outside their BA_DEF_
range, type names C++ or its standard headers reserve, two signals that make one member, a
comment line that would end in a backslash (tests/hal_protocol/test_dbc_codegen.py has one
case each; tests/fuzz/dbc_codegen_fuzz.py mutates the DBC at random to look for more).

Usage: dbc_codegen.py DBC [--header OUT --namespace NS] [--bus-load [--markdown]
                          [--max-load-percent P]] [--check-doc DOC | --update-doc DOC]
"""
from __future__ import annotations

import argparse
import hashlib
import re
import sys
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

# --------------------------------------------------------------------------------------------
# Conventions shared with hal/protocol/e2e_frame.hpp (checked here, relied upon there).
E2E_CRC_SIGNAL = "E2eCrc"          # bits 0..7, Intel, unsigned
E2E_COUNTER_SIGNAL = "E2eCounter"  # bits 8..11, Intel, unsigned
E2E_LAYOUT = {E2E_CRC_SIGNAL: (0, 8), E2E_COUNTER_SIGNAL: (8, 4)}
MAX_CLASSICAL_DLC = 8
MAX_STANDARD_ID = 0x7FF
NO_RECEIVER = "Vector__XXX"
# Types of the hand-written support headers (hal/protocol/*.hpp) that generated message structs
# and enums share a namespace with.
RESERVED_CPP_NAMES = frozenset((
    "SignalStatus", "CodecStatus", "CodecResult", "SignalInfo", "PackedFrame", "Unpacked",
    "RawEncoding", "E2eStatus", "E2eCounters", "E2eReceiver", "E2eReceiverConfig",
    "MessageReceiver", "Received", "GeneratedMessage", "MessageTypes"))

CPP_KEYWORDS = frozenset(
    "alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t "
    "char16_t char32_t class compl concept const consteval constexpr constinit const_cast "
    "continue co_await co_return co_yield decltype default delete do double dynamic_cast else "
    "enum explicit export extern false float for friend goto if inline int long mutable "
    "namespace new noexcept not not_eq nullptr operator or or_eq private protected public "
    "register reinterpret_cast requires return short signed sizeof static static_assert "
    "static_cast struct switch template this thread_local throw true try typedef typeid "
    "typename union unsigned using virtual void volatile wchar_t while xor xor_eq".split())


# Names a generated struct or enum may not take although they are not keywords: the types and
# the macros of the standard headers the generated header includes (a struct named size_t or
# an enum named INT8_MAX does not compile), and the identifiers C++ reserves ([lex.name]).
CPP_STD_NAMES = frozenset(
    "std size_t ptrdiff_t nullptr_t max_align_t byte int8_t int16_t int32_t int64_t uint8_t "
    "uint16_t uint32_t uint64_t intptr_t uintptr_t intmax_t uintmax_t array span string_view "
    "tuple type_identity numeric_limits NULL offsetof".split())
_STD_MACRO_RE = re.compile(r"U?INT(?:\d+|PTR|MAX|_FAST\d+|_LEAST\d+)_(?:MIN|MAX|C)|U?INT\d+_C|U?INTMAX_C"
                           r"|SIZE_MAX|PTRDIFF_(?:MIN|MAX)|SIG_ATOMIC_(?:MIN|MAX)|WCHAR_(?:MIN|MAX)"
                           r"|WINT_(?:MIN|MAX)|__\w*|_[A-Z]\w*|\w*__\w*")


def cpp_name_problem(name: str) -> str | None:
    """Why `name` cannot name a generated C++ type, or None if it can."""
    if name in CPP_KEYWORDS:
        return "is a C++ keyword"
    if name in CPP_STD_NAMES or _STD_MACRO_RE.fullmatch(name):
        return "is a name of the C++ standard library or reserved by C++"
    if name in RESERVED_CPP_NAMES:
        return "is a name of hal/protocol"
    return None


class DbcError(Exception):
    """A DBC the generator cannot or will not translate; str() is 'file:line: error: ...'."""


# --------------------------------------------------------------------------------------------
# Tokenizer

@dataclass(frozen=True)
class Token:
    kind: str  # "string", "number", "ident" or "punct"
    text: str
    line: int


_TOKEN_RE = re.compile(
    r"(?P<newline>\n)"
    r"|(?P<space>[ \t\r\f\v]+)"
    r'|(?P<string>"(?:[^"\\]|\\.)*")'
    r"|(?P<number>[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?)"
    r"|(?P<ident>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<punct>[:;|@()\[\],+\-])")


def tokenize(text: str, path: str) -> list[Token]:
    tokens: list[Token] = []
    line = 1
    pos = 0
    while pos < len(text):
        match = _TOKEN_RE.match(text, pos)
        if match is None:
            raise DbcError(f"{path}:{line}: error: unexpected character {text[pos]!r}")
        kind = match.lastgroup
        lexeme = match.group()
        if kind == "string":
            tokens.append(Token("string", lexeme[1:-1].replace('\\"', '"'), line))
        elif kind in ("number", "ident", "punct"):
            tokens.append(Token(kind, lexeme, line))
        line += lexeme.count("\n")
        pos = match.end()
    return tokens


# --------------------------------------------------------------------------------------------
# Model

@dataclass
class Signal:
    name: str
    start: int
    length: int
    little_endian: bool
    signed: bool
    scale: Fraction
    offset: Fraction
    minimum: Fraction
    maximum: Fraction
    unit: str
    receivers: list[str]
    line: int
    comment: str = ""
    comment_line: int = 0  # line of the CM_ statement, for messages about it
    values: dict[int, str] = field(default_factory=dict)
    values_line: int = 0  # line of the VAL_ statement, for messages about it
    # Filled in by validate():
    raw_min: int = 0
    raw_max: int = 0

    @property
    def field_min(self) -> int:
        return -(1 << (self.length - 1)) if self.signed else 0

    @property
    def field_max(self) -> int:
        return (1 << (self.length - 1)) - 1 if self.signed else (1 << self.length) - 1

    @property
    def kind(self) -> str:
        """'enum' (has VAL_), 'integer' (scale 1, offset 0) or 'scaled' (physical double)."""
        if self.values:
            return "enum"
        if self.scale == 1 and self.offset == 0:
            return "integer"
        return "scaled"

    def frame_bits(self) -> list[int]:
        """Frame bit positions (8 * byte + bit) occupied, LSB first for Intel, MSB first else."""
        if self.little_endian:
            return [self.start + i for i in range(self.length)]
        bits = []
        pos = self.start
        for _ in range(self.length):
            bits.append(pos)
            pos = pos + 15 if pos % 8 == 0 else pos - 1
        return bits

    def word_shift(self) -> int:
        """Shift of the field's LSB in the little-endian (Intel) or big-endian (Motorola) word."""
        if self.little_endian:
            return self.start
        msb_in_be_word = (7 - self.start // 8) * 8 + self.start % 8
        return msb_in_be_word - (self.length - 1)


@dataclass
class Message:
    can_id: int
    name: str
    dlc: int
    sender: str
    line: int
    signals: list[Signal] = field(default_factory=list)
    comment: str = ""
    comment_line: int = 0
    attributes: dict[str, object] = field(default_factory=dict)
    attribute_lines: dict[str, int] = field(default_factory=dict)  # BA_ lines, for messages

    @property
    def payload_signals(self) -> list[Signal]:
        return [s for s in self.signals if s.name not in E2E_LAYOUT]

    @property
    def receivers(self) -> list[str]:
        seen: list[str] = []
        for sig in self.signals:
            for node in sig.receivers:
                if node != NO_RECEIVER and node not in seen:
                    seen.append(node)
        return seen


@dataclass
class AttributeDef:
    scope: str  # "" (network), "BU_", "BO_", "SG_", "EV_"
    name: str
    kind: str   # INT, HEX, FLOAT, STRING, ENUM
    enum_values: list[str]
    default: object = None
    line: int = 0
    minimum: Fraction | None = None  # INT, HEX, FLOAT: the BA_DEF_ range ("0 0": none)
    maximum: Fraction | None = None


@dataclass
class Network:
    path: str
    version: str = ""
    nodes: list[str] = field(default_factory=list)
    messages: list[Message] = field(default_factory=list)
    comment: str = ""
    node_comments: dict[str, str] = field(default_factory=dict)
    attribute_defs: dict[str, AttributeDef] = field(default_factory=dict)
    network_attributes: dict[str, object] = field(default_factory=dict)
    sha256: str = ""

    def message(self, can_id: int, line: int) -> Message:
        for msg in self.messages:
            if msg.can_id == can_id:
                return msg
        raise DbcError(f"{self.path}:{line}: error: no BO_ with ID {can_id}")

    def attribute(self, msg: Message, name: str) -> object:
        """Message attribute value (BA_ or BA_DEF_DEF_); ENUM attributes as their name."""
        definition = self.attribute_defs.get(name)
        if definition is None:
            return None
        value = msg.attributes.get(name, definition.default)
        return value

    def network_attribute(self, name: str) -> object:
        definition = self.attribute_defs.get(name)
        if definition is None:
            return None
        return self.network_attributes.get(name, definition.default)


# --------------------------------------------------------------------------------------------
# Parser

# Numbers the DBC may write. Exact arithmetic (Fraction) on "1e99999999" would build an integer
# of a hundred million digits; every value must also survive the conversion to a C++ double.
MAX_NUMBER_DIGITS = 40
MAX_DECIMAL_EXPONENT = 300
MAX_MAGNITUDE = Fraction(10) ** MAX_DECIMAL_EXPONENT


def _number(token: Token, path: str) -> Fraction:
    if token.kind != "number":
        raise DbcError(f"{path}:{token.line}: error: expected a number, got {token.text!r}")
    mantissa, _, exponent = token.text.lower().partition("e")
    digits = mantissa.lstrip("+-").replace(".", "").lstrip("0")
    exponent_digits = exponent.lstrip("+-").lstrip("0")
    if (len(digits) > MAX_NUMBER_DIGITS or len(exponent_digits) > 3
            or (exponent_digits and int(exponent_digits) > MAX_DECIMAL_EXPONENT)):
        raise DbcError(f"{path}:{token.line}: error: number {token.text[:48]!r} is out of range (at most "
                       f"{MAX_NUMBER_DIGITS} digits and a decimal exponent within +-{MAX_DECIMAL_EXPONENT})")
    value = Fraction(token.text)
    if abs(value) > MAX_MAGNITUDE or (value != 0 and abs(value) < 1 / MAX_MAGNITUDE):
        raise DbcError(f"{path}:{token.line}: error: number {token.text!r} is out of range "
                       f"(magnitude 1e-{MAX_DECIMAL_EXPONENT}..1e{MAX_DECIMAL_EXPONENT})")
    return value


def _integer(token: Token, path: str) -> int:
    value = _number(token, path)
    if value.denominator != 1:
        raise DbcError(f"{path}:{token.line}: error: expected an integer, got {token.text!r}")
    return int(value)


# The attributes the generator reads, with the types it can read them as.
ATTRIBUTE_KINDS = {"GenMsgCycleTime": ("INT", "HEX"), "E2EDataID": ("INT", "HEX"),
                   "Baudrate": ("INT", "HEX"), "ProtocolMajorVersion": ("INT", "HEX"),
                   "HilLockstepOnly": ("ENUM",)}


class Parser:
    # Statements that end at the end of their line; every other keyword ends at ';'.
    _LINE_STATEMENTS = {"BO_", "SG_", "BU_"}

    def __init__(self, text: str, path: str):
        self.path = path
        self.tokens = tokenize(text, path)
        self.pos = 0
        self.net = Network(path=path, sha256=hashlib.sha256(text.encode("utf-8")).hexdigest())
        self._current: Message | None = None

    # -- token helpers
    def _error(self, token: Token | None, text: str) -> DbcError:
        line = token.line if token else (self.tokens[-1].line if self.tokens else 1)
        return DbcError(f"{self.path}:{line}: error: {text}")

    def _peek(self) -> Token | None:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def _next(self) -> Token:
        token = self._peek()
        if token is None:
            raise self._error(None, "unexpected end of file")
        self.pos += 1
        return token

    def _expect(self, text: str) -> Token:
        token = self._next()
        if token.text != text:
            raise self._error(token, f"expected {text!r}, got {token.text!r}")
        return token

    def _expect_kind(self, kind: str) -> Token:
        token = self._next()
        if token.kind != kind:
            raise self._error(token, f"expected a {kind}, got {token.text!r}")
        return token

    def _until_semicolon(self) -> list[Token]:
        body: list[Token] = []
        while True:
            token = self._next()
            if token.text == ";" and token.kind == "punct":
                return body
            body.append(token)

    def _rest_of_line(self, line: int) -> list[Token]:
        body: list[Token] = []
        while (token := self._peek()) is not None and token.line == line:
            body.append(token)
            self.pos += 1
        return body

    # -- statements
    def parse(self) -> Network:
        while (token := self._peek()) is not None:
            if token.kind != "ident":
                raise self._error(token, f"expected a keyword, got {token.text!r}")
            self.pos += 1
            handler = getattr(self, f"_parse_{token.text}", None)
            if handler is not None:
                handler(token)
            elif token.text in ("SIG_VALTYPE_", "SIG_GROUP_", "SG_MUL_VAL_", "EV_", "ENVVAR_DATA_",
                                "SGTYPE_", "SIG_TYPE_REF_", "BA_DEF_REL_", "BA_REL_",
                                "BA_DEF_DEF_REL_", "BU_SG_REL_", "BU_EV_REL_", "BU_BO_REL_"):
                raise self._error(token, f"{token.text} is not supported by this generator")
            elif token.text in ("VAL_TABLE_", "BO_TX_BU_", "CAT_DEF_", "CAT_", "FILTER"):
                self._until_semicolon()  # harmless for the codec: no effect on the wire format
            else:
                raise self._error(token, f"unknown keyword {token.text!r}")
        return self.net

    def _parse_VERSION(self, _keyword: Token) -> None:
        self.net.version = self._expect_kind("string").text

    def _parse_NS_(self, _keyword: Token) -> None:
        self._expect(":")
        # The new-symbols list names keywords; it ends where BS_ (or BU_) starts.
        while (token := self._peek()) is not None and token.text not in ("BS_", "BU_"):
            self.pos += 1

    def _parse_BS_(self, keyword: Token) -> None:
        self._expect(":")
        if self._rest_of_line(keyword.line):
            raise self._error(keyword, "BS_ bit timing is obsolete and not supported; leave it empty")

    def _parse_BU_(self, keyword: Token) -> None:
        self._expect(":")
        nodes = self._rest_of_line(keyword.line)
        for node in nodes:
            if node.kind != "ident":
                raise self._error(node, f"bad node name {node.text!r}")
            self.net.nodes.append(node.text)

    def _parse_BO_(self, keyword: Token) -> None:
        body = self._rest_of_line(keyword.line)
        # BO_ <id> <name>: <dlc> <sender>
        if len(body) != 5 or body[2].text != ":" or body[1].kind != "ident":
            raise self._error(keyword, "expected 'BO_ <id> <name>: <dlc> <sender>'")
        raw_id = _integer(body[0], self.path)
        if raw_id & 0x80000000:
            raise self._error(keyword, f"{body[1].text}: extended (29-bit) IDs are not supported")
        msg = Message(can_id=raw_id, name=body[1].text, dlc=_integer(body[3], self.path),
                      sender=body[4].text, line=keyword.line)
        self.net.messages.append(msg)
        self._current = msg

    def _parse_SG_(self, keyword: Token) -> None:
        if self._current is None:
            raise self._error(keyword, "SG_ outside a BO_")
        t = self._rest_of_line(keyword.line)
        # SG_ name [mux] : start|length@order sign (scale,offset) [min|max] "unit" receivers
        if len(t) >= 2 and t[1].text != ":":
            raise self._error(keyword, f"{t[0].text}: multiplexed signals are not supported")
        texts = [x.text for x in t]
        expected = ["<name>", ":", "<start>", "|", "<length>", "@", "<order>", "<sign>", "(",
                    "<scale>", ",", "<offset>", ")", "[", "<min>", "|", "<max>", "]", "<unit>"]
        if len(t) < len(expected) or any(e[0] != "<" and e != got
                                         for e, got in zip(expected, texts)):
            raise self._error(keyword, "expected 'SG_ <name> : <start>|<length>@<order><sign> "
                                       "(<scale>,<offset>) [<min>|<max>] \"<unit>\" <receivers>'")
        order = texts[6]
        if order not in ("0", "1"):
            raise self._error(keyword, f"{texts[0]}: byte order must be 0 or 1, got {order}")
        if texts[7] not in ("+", "-"):
            raise self._error(keyword, f"{texts[0]}: sign must be + or -, got {texts[7]}")
        if t[18].kind != "string":
            raise self._error(keyword, f"{texts[0]}: unit must be a string")
        receivers = [x.text for x in t[19:] if x.text != ","]
        self._current.signals.append(Signal(
            name=texts[0], start=_integer(t[2], self.path), length=_integer(t[4], self.path),
            little_endian=order == "1", signed=texts[7] == "-",
            scale=_number(t[9], self.path), offset=_number(t[11], self.path),
            minimum=_number(t[14], self.path), maximum=_number(t[16], self.path),
            unit=t[18].text, receivers=receivers, line=keyword.line))

    def _parse_CM_(self, keyword: Token) -> None:
        body = self._until_semicolon()
        if len(body) == 1 and body[0].kind == "string":
            self.net.comment = body[0].text
        elif len(body) == 3 and body[0].text == "BU_":
            self.net.node_comments[body[1].text] = body[2].text
        elif len(body) == 3 and body[0].text == "BO_" and body[2].kind == "string":
            msg = self.net.message(_integer(body[1], self.path), keyword.line)
            msg.comment, msg.comment_line = body[2].text, keyword.line
        elif len(body) == 4 and body[0].text == "SG_" and body[3].kind == "string":
            msg = self.net.message(_integer(body[1], self.path), keyword.line)
            sig = self._signal(msg, body[2].text, keyword)
            sig.comment, sig.comment_line = body[3].text, keyword.line
        else:
            raise self._error(keyword, "unsupported CM_ form")

    def _signal(self, msg: Message, name: str, where: Token) -> Signal:
        for sig in msg.signals:
            if sig.name == name:
                return sig
        raise self._error(where, f"message {msg.name} has no signal {name}")

    def _parse_BA_DEF_(self, keyword: Token) -> None:
        body = self._until_semicolon()
        scope = ""
        if body and body[0].kind == "ident" and body[0].text in ("BU_", "BO_", "SG_", "EV_"):
            scope = body.pop(0).text
        if len(body) < 2 or body[0].kind != "string":
            raise self._error(keyword, "expected BA_DEF_ [scope] \"name\" TYPE ...")
        kind = body[1].text
        enum_values = [x.text for x in body[2:] if x.kind == "string"] if kind == "ENUM" else []
        if kind not in ("INT", "HEX", "FLOAT", "STRING", "ENUM"):
            raise self._error(keyword, f"unknown attribute type {kind}")
        wanted = ATTRIBUTE_KINDS.get(body[0].text)
        if wanted is not None and kind not in wanted:
            raise self._error(keyword, f"attribute {body[0].text} must be defined as {' or '.join(wanted)}, "
                                       f"not {kind}")
        if body[0].text == "HilLockstepOnly" and sorted(enum_values) != ["No", "Yes"]:
            raise self._error(keyword, 'attribute HilLockstepOnly must be ENUM "No","Yes"')
        definition = AttributeDef(scope, body[0].text, kind, enum_values, line=keyword.line)
        if kind in ("INT", "HEX", "FLOAT"):
            if len(body) != 4:
                raise self._error(keyword, f"expected BA_DEF_ [scope] \"{body[0].text}\" {kind} <min> <max>")
            low, high = _number(body[2], self.path), _number(body[3], self.path)
            if low > high:
                raise self._error(keyword, f"attribute {body[0].text}: minimum {body[2].text} above maximum "
                                           f"{body[3].text}")
            if (low, high) != (0, 0):
                definition.minimum, definition.maximum = low, high
        self.net.attribute_defs[body[0].text] = definition

    def _attribute_value(self, definition: AttributeDef, token: Token) -> object:
        if definition.kind == "STRING":
            return token.text
        if definition.kind == "ENUM":
            if token.kind == "string":
                if token.text not in definition.enum_values:
                    raise self._error(token, f"{token.text!r} is no value of {definition.name}")
                return token.text
            index = _integer(token, self.path)
            if not 0 <= index < len(definition.enum_values):
                raise self._error(token, f"index {index} out of range for {definition.name}")
            return definition.enum_values[index]
        value = _number(token, self.path)
        if definition.kind in ("INT", "HEX") and value.denominator != 1:
            raise self._error(token, f"{definition.name} is an {definition.kind} attribute, got {token.text!r}")
        if definition.minimum is not None and not definition.minimum <= value <= definition.maximum:
            raise self._error(token, f"{definition.name} = {token.text} outside its BA_DEF_ range "
                                     f"{decimal(definition.minimum)}..{decimal(definition.maximum)} "
                                     f"(line {definition.line})")
        return value

    def _parse_BA_DEF_DEF_(self, keyword: Token) -> None:
        body = self._until_semicolon()
        if len(body) != 2 or body[0].kind != "string":
            raise self._error(keyword, "expected BA_DEF_DEF_ \"name\" value")
        definition = self.net.attribute_defs.get(body[0].text)
        if definition is None:
            raise self._error(keyword, f"BA_DEF_DEF_ for undefined attribute {body[0].text}")
        definition.default = self._attribute_value(definition, body[1])

    def _parse_BA_(self, keyword: Token) -> None:
        body = self._until_semicolon()
        if not body or body[0].kind != "string":
            raise self._error(keyword, "expected BA_ \"name\" ...")
        definition = self.net.attribute_defs.get(body[0].text)
        if definition is None:
            raise self._error(keyword, f"BA_ for undefined attribute {body[0].text}")
        if len(body) == 2:
            self.net.network_attributes[definition.name] = self._attribute_value(definition,
                                                                                 body[1])
        elif len(body) == 4 and body[1].text == "BO_":
            msg = self.net.message(_integer(body[2], self.path), keyword.line)
            msg.attributes[definition.name] = self._attribute_value(definition, body[3])
            msg.attribute_lines[definition.name] = keyword.line
        elif len(body) >= 3 and body[1].text in ("BU_", "SG_", "EV_"):
            pass  # node, signal and env-var attributes do not affect the codec
        else:
            raise self._error(keyword, "unsupported BA_ form")

    def _parse_VAL_(self, keyword: Token) -> None:
        body = self._until_semicolon()
        if len(body) < 2 or body[0].kind != "number":
            raise self._error(keyword, "expected VAL_ <id> <signal> (<value> \"<name>\")*")
        msg = self.net.message(_integer(body[0], self.path), keyword.line)
        sig = self._signal(msg, body[1].text, keyword)
        pairs = body[2:]
        if len(pairs) % 2:
            raise self._error(keyword, f"VAL_ {sig.name}: value without a name")
        for value_token, name_token in zip(pairs[0::2], pairs[1::2]):
            value = _integer(value_token, self.path)
            if name_token.kind != "string":
                raise self._error(name_token, f"VAL_ {sig.name}: names must be strings")
            if value in sig.values:
                raise self._error(name_token, f"VAL_ {sig.name}: value {value} listed twice")
            sig.values[value] = name_token.text
        sig.values_line = keyword.line


def parse_dbc(path: Path) -> Network:
    data = path.read_bytes()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data[:error.start].count(b"\n") + 1
        raise DbcError(f"{path}:{line}: error: not UTF-8 (byte {data[error.start]:#04x}); "
                       "the DBC must be UTF-8 text") from None
    net = Parser(text, str(path)).parse()
    validate(net)
    return net


# --------------------------------------------------------------------------------------------
# Validation: everything the C++ side relies on is checked here, once.

def validate(net: Network) -> None:
    def fail(line: int, text: str) -> None:
        raise DbcError(f"{net.path}:{line}: error: {text}")

    if not net.messages:
        fail(1, "no BO_ messages")
    baudrate = net.network_attribute("Baudrate")
    if baudrate is not None and not (baudrate > 0 and Fraction(baudrate).denominator == 1
                                     and baudrate <= 1 << 32):
        fail(net.attribute_defs["Baudrate"].line, f"Baudrate must be a positive number of bit/s, got "
                                                  f"{decimal(Fraction(baudrate))}")
    ids: dict[int, str] = {}
    names: set[str] = set()
    data_ids: dict[int, str] = {}
    major = net.network_attribute("ProtocolMajorVersion")
    if major is not None and not (0 <= major <= 15 and Fraction(major).denominator == 1):
        fail(net.attribute_defs["ProtocolMajorVersion"].line,
             f"ProtocolMajorVersion must be an integer 0..15 (the high nibble of every E2E data ID), "
             f"got {decimal(Fraction(major))}")
    for msg in net.messages:
        where = msg.line
        if msg.can_id > MAX_STANDARD_ID:
            fail(where, f"{msg.name}: ID {msg.can_id:#x} does not fit 11 bits")
        if msg.can_id in ids:
            fail(where, f"{msg.name}: ID {msg.can_id:#x} already used by {ids[msg.can_id]}")
        ids[msg.can_id] = msg.name
        if msg.name in names:
            fail(where, f"message name {msg.name} used twice")
        if (problem := cpp_name_problem(msg.name)) is not None:
            fail(where, f"message name {msg.name} would clash with a name of hal/protocol or C++: it "
                        f"{problem}")
        names.add(msg.name)
        if not 2 <= msg.dlc <= MAX_CLASSICAL_DLC:
            fail(where, f"{msg.name}: DLC {msg.dlc} outside 2..8 (E2E header needs 2 bytes)")
        if msg.sender not in net.nodes:
            fail(where, f"{msg.name}: sender {msg.sender} is not listed in BU_")
        # Attribute problems point at the BA_ line when there is one, else at the BO_.
        cycle = net.attribute(msg, "GenMsgCycleTime")
        if cycle is None or cycle <= 0 or Fraction(cycle).denominator != 1:
            fail(msg.attribute_lines.get("GenMsgCycleTime", where),
                 f"{msg.name}: needs a positive integer GenMsgCycleTime attribute")
        data_id = net.attribute(msg, "E2EDataID")
        data_id_line = msg.attribute_lines.get("E2EDataID", where)
        if data_id is None or not 0 <= data_id <= 0xFFFF or Fraction(data_id).denominator != 1:
            fail(data_id_line, f"{msg.name}: needs an E2EDataID attribute in 0..65535")
        if int(data_id) in data_ids:
            fail(data_id_line, f"{msg.name}: E2EDataID {int(data_id):#06x} already used by "
                               f"{data_ids[int(data_id)]}")
        data_ids[int(data_id)] = msg.name
        if major is not None and int(data_id) != (int(major) << 12) | msg.can_id:
            fail(data_id_line, f"{msg.name}: E2EDataID must be ProtocolMajorVersion << 12 | ID = "
                               f"{(int(major) << 12) | msg.can_id:#06x}, got {int(data_id):#06x}")
        validate_signals(net, msg, fail)
    validate_value_tables(net, fail)


def comment_problem(comment: str) -> str | None:
    """Why `comment` cannot become a generated /// comment, or None."""
    if any(word.endswith("\\") for word in comment.split()):
        # A // comment line ending in a backslash continues onto the next generated line.
        return "has a word ending in a backslash, which would comment out the generated code after it"
    return None


def validate_signals(net: Network, msg: Message, fail) -> None:
    occupied: dict[int, str] = {}
    signal_names: set[str] = set()
    members: dict[str, str] = {}
    if (problem := comment_problem(msg.comment)) is not None:
        fail(msg.comment_line, f"{msg.name}: the CM_ comment {problem}")
    for sig in msg.signals:
        label = f"{msg.name}.{sig.name}"
        if sig.name in signal_names:
            fail(sig.line, f"{label}: signal name used twice in the message")
        signal_names.add(sig.name)
        if (problem := comment_problem(sig.comment)) is not None:
            fail(sig.comment_line, f"{label}: the CM_ comment {problem}")
        if sig.name not in E2E_LAYOUT:
            member = member_name(net, sig)
            if member in members:
                fail(sig.line, f"{label}: becomes the C++ member {member}, like {msg.name}.{members[member]}")
            members[member] = sig.name
        if not 1 <= sig.length <= 64:
            fail(sig.line, f"{label}: length {sig.length} outside 1..64")
        if not 0 <= sig.start <= 63:
            fail(sig.line, f"{label}: start bit {sig.start} outside 0..63")
        bits = sig.frame_bits()
        if any(not 0 <= b < 64 for b in bits):
            fail(sig.line, f"{label}: runs off the 8-byte frame")
        for bit in bits:
            if bit >= msg.dlc * 8:
                fail(sig.line, f"{label}: bit {bit} lies beyond DLC {msg.dlc}")
            if bit in occupied:
                fail(sig.line, f"{label}: bit {bit} overlaps {occupied[bit]}")
            occupied[bit] = sig.name
        if sig.scale <= 0:
            fail(sig.line, f"{label}: scale must be positive")
        for node in sig.receivers:
            if node != NO_RECEIVER and node not in net.nodes:
                fail(sig.line, f"{label}: receiver {node} is not listed in BU_")
        if sig.minimum == 0 and sig.maximum == 0:
            sig.raw_min, sig.raw_max = sig.field_min, sig.field_max  # [0|0]: no limits
        else:
            raws = []
            for limit in (sig.minimum, sig.maximum):
                raw = (limit - sig.offset) / sig.scale
                if raw.denominator != 1:
                    fail(sig.line, f"{label}: limit {decimal(limit)} is not offset + k * scale; "
                                   "put limits on the resolution grid")
                raws.append(int(raw))
            sig.raw_min, sig.raw_max = raws
            if sig.raw_min > sig.raw_max:
                fail(sig.line, f"{label}: min > max")
            if sig.raw_min < sig.field_min or sig.raw_max > sig.field_max:
                kind = "signed" if sig.signed else "unsigned"
                fail(sig.line, f"{label}: [min|max] needs raw [{sig.raw_min}, {sig.raw_max}] but "
                               f"a {sig.length}-bit {kind} field holds "
                               f"[{sig.field_min}, {sig.field_max}]")
        # The next two cannot fire while the E2E header leaves 52 payload bits; they guard the
        # C++ arithmetic (codec_support.hpp preconditions) should the layout ever change.
        if not sig.signed and sig.raw_max >= 1 << 63:
            fail(sig.line, f"{label}: unsigned raw values of 2^63 and more are not supported "
                           "(the codec carries raw values as int64); use at most 63 bits or "
                           "[min|max] below 2^63")
        if sig.kind == "scaled" and max(abs(sig.raw_min), abs(sig.raw_max)) > 1 << 53:
            fail(sig.line, f"{label}: a scaled signal's raw range must lie within +-2^53, "
                           "where a double still holds every integer")
        if any(abs(raw * sig.scale + sig.offset) > MAX_MAGNITUDE for raw in (sig.raw_min, sig.raw_max)):
            fail(sig.line, f"{label}: the physical range (raw * scale + offset) exceeds 1e{MAX_DECIMAL_EXPONENT}")
        if sig.values and sig.kind != "enum":
            fail(sig.line, f"{label}: internal: value table on a non-enum")
        if sig.values and not (sig.scale == 1 and sig.offset == 0):
            fail(sig.values_line, f"{label}: a VAL_ table needs scale 1 and offset 0")
        for value in sig.values:
            if not sig.raw_min <= value <= sig.raw_max:
                fail(sig.values_line, f"{label}: VAL_ value {value} outside [min|max]")
    for name, (start, length) in E2E_LAYOUT.items():
        sig = next((s for s in msg.signals if s.name == name), None)
        if sig is None:
            fail(msg.line, f"{msg.name}: every frame needs the E2E signal {name} "
                           f"({start}|{length}@1+)")
        if (sig.start, sig.length, sig.little_endian, sig.signed) != (start, length, True, False) \
                or sig.scale != 1 or sig.offset != 0:
            fail(sig.line, f"{msg.name}.{name}: must be exactly {start}|{length}@1+ (1,0)")
    if len(msg.payload_signals) > 64:
        fail(msg.line, f"{msg.name}: more than 64 payload signals")


def validate_value_tables(net: Network, fail) -> None:
    tables: dict[str, Signal] = {}
    message_names = {m.name for m in net.messages}
    for msg in net.messages:
        for sig in msg.payload_signals:
            if not sig.values:
                continue
            if sig.name in message_names or sig.name in RESERVED_CPP_NAMES:
                fail(sig.values_line, f"{msg.name}.{sig.name}: the C++ enum {sig.name} would clash "
                                      "with a message or a name of hal/protocol")
            if (problem := cpp_name_problem(sig.name)) is not None:
                fail(sig.values_line, f"{msg.name}.{sig.name}: a VAL_ table makes {sig.name} a C++ enum, "
                                      f"but {sig.name} {problem}")
            first = tables.setdefault(sig.name, sig)
            if first is not sig and (first.values != sig.values or first.length != sig.length
                                     or first.signed != sig.signed):
                fail(sig.values_line, f"{msg.name}.{sig.name}: signals named {sig.name} share one "
                                      f"C++ enum, so their VAL_ tables and fields must be "
                                      f"identical (first defined on line {first.values_line})")
            seen: set[str] = set()
            for name in sig.values.values():
                identifier = enumerator(name)
                if identifier in seen:
                    fail(sig.values_line, f"{msg.name}.{sig.name}: VAL_ names collide as "
                                          f"{identifier}")
                seen.add(identifier)


# --------------------------------------------------------------------------------------------
# Naming and number formatting

def snake_case(name: str) -> str:
    text = re.sub(r"([A-Z]+)([A-Z][a-z])", r"\1_\2", name)
    text = re.sub(r"([a-z0-9])([A-Z])", r"\1_\2", text)
    return text.lower()


def unit_suffix(unit: str, where: str) -> str:
    if unit == "":
        return ""
    if unit == "%":
        return "_percent"
    text = unit.replace("/", "_per_")
    if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", text):
        raise DbcError(f"{where}: error: unit {unit!r} has no identifier form; use SI names")
    return "_" + text


def member_name(net: Network, sig: Signal) -> str:
    name = snake_case(sig.name) + unit_suffix(sig.unit, f"{net.path}:{sig.line}")
    if name in CPP_KEYWORDS:
        name += "_"
    return name


def enumerator(name: str) -> str:
    text = re.sub(r"[^A-Za-z0-9]+", "_", name).strip("_").lower()
    if not text or text[0].isdigit():
        text = "v_" + text
    if text in CPP_KEYWORDS:
        text += "_"
    return text


def decimal(value: Fraction) -> str:
    """Exact, shortest decimal text of a value that came from a decimal literal."""
    if value.denominator == 1:
        return str(value.numerator)
    for digits in range(1, 40):
        scaled = value * 10 ** digits
        if scaled.denominator == 1:
            sign = "-" if scaled < 0 else ""
            text = str(abs(scaled.numerator)).rjust(digits + 1, "0")
            return f"{sign}{text[:-digits]}.{text[-digits:]}"
    return repr(float(value))


def cpp_double(value: Fraction) -> str:
    """C++ literal that parses to the same double as the DBC text (Python's float() and strtod
    both round correctly, and repr() is the shortest round-tripping form)."""
    text = repr(float(value))
    return text if any(c in text for c in ".en") else text + ".0"


def cpp_int64(value: int) -> str:
    return f"std::int64_t{{{value}}}"


def cpp_uint64(value: int) -> str:
    return f"std::uint64_t{{{value}U}}"


def cpp_string(text: str) -> str:
    """A C++ string literal of `text`: quotes, backslashes and control characters escaped (octal,
    three digits, so that no following character can extend the escape)."""
    escaped = "".join("\\" + c if c in '"\\' else f"\\{ord(c):03o}" if ord(c) < 0x20 or ord(c) == 0x7F
                      else c for c in text)
    return '"' + escaped + '"'


def integer_type(length: int, signed: bool) -> str:
    for width in (8, 16, 32, 64):
        if length <= width:
            return f"std::{'' if signed else 'u'}int{width}_t"
    raise AssertionError("length > 64")


def doc_lines(text: str, indent: str, width: int = 96) -> list[str]:
    words = text.split()
    lines: list[str] = []
    current = ""
    for word in words:
        if current and len(indent) + 4 + len(current) + 1 + len(word) > width:
            lines.append(current)
            current = word
        else:
            current = f"{current} {word}" if current else word
    if current:
        lines.append(current)
    return [f"{indent}/// {line}" for line in lines]


def api_overview(namespace: str, net: Network) -> str:
    """The comment block at the top of the generated header: the whole API in one place."""
    example = next((m for m in net.messages
                    if any(s.kind == "scaled" for s in m.payload_signals)), net.messages[0])
    first = example.payload_signals[0] if example.payload_signals else None
    member = member_name(net, first) if first else ""
    lines = f"""
 API (namespace {namespace}; library target excavator_protocol; OS-free, allocation-free,
 nothing throws; every function is O(DLC)):

   struct <Message> {{ static constexpr kId, kDlc, kCycleTime_ms, kE2eDataId, kLockstepOnly,
                      kSignals (SignalInfo per payload signal); <physical members, unit in name> }};
   PackedFrame pack(const <Message>& msg, std::uint8_t alive_counter);
       -> {{id, dlc, data[8] with CRC and counter filled in, result}}. result.ok(): send
          payload(); otherwise (saturated: a value beyond [min|max] was clamped; invalid: NaN or
          an unlisted enum) the frame is well-formed but must NOT be sent (docs/PROTOCOL.md).
   Unpacked<Message> unpack<Message>(std::span<const std::uint8_t> payload);
       -> {{result, msg}}. result: ok | out_of_range (a raw value outside [min|max] or without
          VAL_ entry: a fault, do not use msg) | wrong_length. Does not check CRC or counter.
   MessageReceiver<Message> (message_receiver.hpp): E2E check (length, CRC with data ID,
       alive counter, timeout) and unpack in one call, every outcome counted.
   bool is_known_id(id); kMessageIds; MessageTypes (std::tuple of every message type).
   set_signal(msg, i, physical) / get_signal(msg, i): access by kSignals index, for tools.

 Example (sender):   {example.name} msg{{}};{f" msg.{member} = ...;" if member else ""}
                     const PackedFrame f = pack(msg, counter); counter = e2e_next_counter(counter);
                     if (f.result.ok()) {{ send(f.id, f.payload()); }} else {{ latch a fault; }}
 Example (receiver): MessageReceiver<{example.name}> rx{{1, timeout_ticks}};  // one per ID
                     const auto r = rx.receive(bytes, now_ticks);
                     if (r.usable()) {{ use(r.msg); }} else {{ latch a fault (r.e2e, r.codec say why); }}
                     ... and every tick: if (rx.timed_out(now_ticks)) {{ latch a timeout fault; }}
"""
    return lines.strip("\n")


# --------------------------------------------------------------------------------------------
# C++ emission

class CppWriter:
    def __init__(self, net: Network, namespace: str):
        self.net = net
        self.namespace = namespace
        self.out: list[str] = []

    def emit(self, line: str = "") -> None:
        self.out.append(line)

    def header(self) -> str:
        net = self.net
        dbc_name = Path(net.path).name
        self.emit(f"// GENERATED by hal/codegen/dbc_codegen.py from {dbc_name}. Do not edit: change")
        self.emit("// the DBC and rebuild. Arithmetic lives in hal/protocol/codec_support.hpp, the result")
        self.emit("// types in codec_result.hpp, the E2E convention in e2e_frame.hpp.")
        self.emit("//")
        self.out += [f"//{line}" if line else "//" for line in
                     api_overview(self.namespace, net).split("\n")]
        self.emit("#pragma once")
        self.emit()
        for include in ("array", "cstddef", "cstdint", "limits", "span", "string_view", "tuple",
                        "type_traits"):
            self.emit(f"#include <{include}>")
        self.emit()
        self.emit('#include "hal/protocol/codec_result.hpp"')
        self.emit('#include "hal/protocol/codec_support.hpp"')
        self.emit('#include "hal/protocol/e2e_frame.hpp"')
        self.emit()
        self.emit(f"namespace {self.namespace} {{")
        self.emit()
        if self.namespace != "hal::protocol":
            self.emit("// The support code (codec_support.hpp, e2e_frame.hpp) lives in hal::protocol.")
            self.emit("using namespace ::hal::protocol;")
            self.emit()
        self.emit(f"inline constexpr std::string_view kDbcFile = {cpp_string(dbc_name)};")
        self.emit(f"inline constexpr std::string_view kDbcVersion = {cpp_string(net.version)};")
        self.emit("/// SHA-256 of the DBC text this header was generated from.")
        self.emit(f"inline constexpr std::string_view kDbcSha256 = {cpp_string(net.sha256)};")
        baudrate = net.network_attribute("Baudrate")
        if baudrate is not None:
            self.emit(f"inline constexpr std::uint32_t kBitRate_bit_per_s = {int(baudrate)}U;")
        major = net.network_attribute("ProtocolMajorVersion")
        if major is not None:
            self.emit("/// High nibble of every E2E data ID: a peer built from another major version")
            self.emit("/// fails every CRC check.")
            self.emit(f"inline constexpr std::uint8_t kProtocolMajorVersion = {int(major)}U;")
        self.emit()
        self.emit_enums()
        for msg in net.messages:
            self.emit_message(msg)
        self.emit_catalogue()
        self.emit(f"}}  // namespace {self.namespace}")
        return "\n".join(self.out) + "\n"

    # -- enums
    def emit_enums(self) -> None:
        done: set[str] = set()
        for msg in self.net.messages:
            for sig in msg.payload_signals:
                if not sig.values or sig.name in done:
                    continue
                done.add(sig.name)
                users = [f"{m.name}.{s.name}" for m in self.net.messages
                         for s in m.payload_signals if s.name == sig.name]
                underlying = integer_type(sig.length, sig.signed)
                self.out += doc_lines(f"Value table (DBC VAL_) of {', '.join(users)}.", "")
                self.emit(f"enum class {sig.name} : {underlying} {{")
                for value, name in sorted(sig.values.items()):
                    self.emit(f"  {enumerator(name)} = {value},")
                self.emit("};")
                self.emit()
                self.emit(f"/// True if `value` is listed in the DBC value table of {sig.name}. O(1).")
                self.emit(f"[[nodiscard]] constexpr bool is_listed({sig.name} value) noexcept {{")
                self.emit("  switch (value) {")
                for _, name in sorted(sig.values.items()):
                    self.emit(f"    case {sig.name}::{enumerator(name)}:")
                self.emit("      return true;")
                self.emit("  }")
                self.emit("  return false;")
                self.emit("}")
                self.emit()
                self.emit(f"/// DBC name of `value` (\"unlisted\" for a value without one). O(1).")
                self.emit(f"[[nodiscard]] constexpr std::string_view to_string({sig.name} value) "
                          "noexcept {")
                self.emit("  switch (value) {")
                for _, name in sorted(sig.values.items()):
                    self.emit(f"    case {sig.name}::{enumerator(name)}:")
                    self.emit(f"      return {cpp_string(name)};")
                self.emit("  }")
                self.emit('  return "unlisted";')
                self.emit("}")
                self.emit()

    # -- one message
    def field_type(self, sig: Signal) -> str:
        if sig.kind == "enum":
            return sig.name
        if sig.kind == "integer":
            return integer_type(sig.length, sig.signed)
        return "double"

    def default_value(self, sig: Signal) -> str:
        if sig.kind == "enum":
            value = 0 if 0 in sig.values else min(sig.values)
            return f"{sig.name}::{enumerator(sig.values[value])}"
        if sig.kind == "integer":
            return "0"
        return "0.0"

    def emit_message(self, msg: Message) -> None:
        net = self.net
        cycle = int(net.attribute(msg, "GenMsgCycleTime"))
        data_id = int(net.attribute(msg, "E2EDataID"))
        lockstep = net.attribute(msg, "HilLockstepOnly") == "Yes"
        payload = msg.payload_signals
        if msg.comment:
            self.out += doc_lines(msg.comment, "")
        receivers = ", ".join(msg.receivers) or "nobody"
        self.emit(f"/// ID {msg.can_id:#05x}, DLC {msg.dlc}, every {cycle} ms, "
                  f"{msg.sender} -> {receivers}.")
        self.emit(f"struct {msg.name} {{")
        self.emit(f"  static constexpr std::string_view kName = {cpp_string(msg.name)};")
        self.emit(f"  static constexpr std::uint32_t kId = {msg.can_id:#05x}U;")
        self.emit(f"  static constexpr std::size_t kDlc = {msg.dlc}U;")
        self.emit(f"  static constexpr std::uint32_t kCycleTime_ms = {cycle}U;")
        self.emit(f"  static constexpr std::uint16_t kE2eDataId = {data_id:#06x}U;")
        self.emit(f"  static constexpr bool kLockstepOnly = {'true' if lockstep else 'false'};")
        self.emit(f"  static constexpr std::string_view kSender = {cpp_string(msg.sender)};")
        self.emit(f"  static constexpr std::size_t kSignalCount = {len(payload)}U;")
        if payload:
            self.emit("  static constexpr std::array<SignalInfo, kSignalCount> kSignals{{")
            for sig in payload:
                self.emit(f"      {{{cpp_string(sig.name)}, {cpp_string(sig.unit)}, {sig.start}U, "
                          f"{sig.length}U, {'true' if sig.little_endian else 'false'}, "
                          f"{'true' if sig.signed else 'false'}, {cpp_double(sig.scale)}, "
                          f"{cpp_double(sig.offset)}, "
                          f"{cpp_double(sig.raw_min * sig.scale + sig.offset)}, "
                          f"{cpp_double(sig.raw_max * sig.scale + sig.offset)}}},")
            self.emit("  }};")
        else:
            self.emit("  static constexpr std::array<SignalInfo, 0> kSignals{};")
        for sig in payload:
            self.emit()
            lo = decimal(sig.raw_min * sig.scale + sig.offset)
            hi = decimal(sig.raw_max * sig.scale + sig.offset)
            unit = f" {sig.unit}" if sig.unit else ""
            order = "Intel" if sig.little_endian else "Motorola"
            summary = (f"{sig.comment} " if sig.comment else "") + (
                f"Range [{lo}, {hi}]{unit}, resolution {decimal(sig.scale)}{unit}; "
                f"{sig.length}-bit {'signed' if sig.signed else 'unsigned'} {order} field "
                f"at bit {sig.start}.")
            self.out += doc_lines(summary, "  ")
            self.emit(f"  {self.field_type(sig)} {member_name(net, sig)} = {self.default_value(sig)};")
        self.emit("};")
        self.emit()
        self.emit_pack(msg)
        self.emit_unpack(msg)
        self.emit_reflection(msg)

    def emit_pack(self, msg: Message) -> None:
        self.emit(f"/// Packs `msg` into one E2E-protected {msg.name} frame: alive counter = low 4 bits of")
        self.emit("/// `alive_counter`, CRC computed last over the data ID and bytes 1..kDlc-1. Out-of-range")
        self.emit("/// values are clamped to the DBC limit (saturated), NaN and unlisted enums get a")
        self.emit("/// placeholder (invalid); either way result.signal_mask names the signals and the frame")
        self.emit("/// must not be sent. O(1); no allocation; never throws.")
        maybe = "" if msg.payload_signals else "[[maybe_unused]] "
        self.emit(f"[[nodiscard]] inline PackedFrame pack({maybe}const {msg.name}& msg, "
                  "std::uint8_t alive_counter) noexcept {")
        self.emit("  PackedFrame packed{};")
        self.emit(f"  packed.id = {msg.name}::kId;")
        self.emit(f"  packed.dlc = static_cast<std::uint8_t>({msg.name}::kDlc);")
        self.emit("  std::uint64_t le = 0U;")
        self.emit("  std::uint64_t be = 0U;")
        self.emit("  le = insert_field(le, std::int64_t{alive_counter & kE2eCounterMask}, "
                  f"{E2E_LAYOUT[E2E_COUNTER_SIGNAL][0]}U, {E2E_LAYOUT[E2E_COUNTER_SIGNAL][1]}U);")
        for index, sig in enumerate(msg.payload_signals):
            member = f"msg.{member_name(self.net, sig)}"
            if sig.kind == "scaled":
                call = (f"encode_scaled({member}, {cpp_double(sig.scale)}, {cpp_double(sig.offset)}, "
                        f"{cpp_int64(sig.raw_min)}, {cpp_int64(sig.raw_max)})")
            elif sig.kind == "integer" and sig.signed:
                call = f"encode_signed({member}, {cpp_int64(sig.raw_min)}, {cpp_int64(sig.raw_max)})"
            elif sig.kind == "integer":
                call = (f"encode_unsigned({member}, {cpp_uint64(sig.raw_min)}, "
                        f"{cpp_uint64(sig.raw_max)})")
            else:
                call = (f"encode_enum(static_cast<std::int64_t>({member}), is_listed({member}), "
                        f"{cpp_int64(sig.raw_min)}, {cpp_int64(sig.raw_max)})")
            word = "le" if sig.little_endian else "be"
            self.emit("  {")
            self.emit(f"    const RawEncoding encoded = {call};")
            self.emit(f"    packed.result.note(encoded.status, {index}U);")
            self.emit(f"    {word} = insert_field({word}, encoded.raw, {sig.word_shift()}U, "
                      f"{sig.length}U);")
            self.emit("  }")
        self.emit("  store_frame_words(le, be, packed.data);")
        self.emit(f"  packed.data[kE2eCrcByte] = e2e_crc({msg.name}::kE2eDataId, packed.payload());")
        self.emit("  return packed;")
        self.emit("}")
        self.emit()

    def emit_unpack(self, msg: Message) -> None:
        payload = msg.payload_signals
        self.emit(f"/// Decodes a {msg.name} payload (exactly kDlc bytes) and checks every raw value against")
        self.emit("/// the DBC [min|max] (enums: against VAL_). CRC and counter are NOT checked here: use an")
        self.emit("/// E2eReceiver first, or MessageReceiver for both. O(1); no allocation; never throws.")
        self.emit("/// Called as unpack<" + msg.name + ">(payload) (codec_result.hpp), which finds this overload.")
        self.emit(f"[[nodiscard]] inline Unpacked<{msg.name}> unpack_payload("
                  f"std::type_identity<{msg.name}> /*message*/,")
        self.emit("                                                std::span<const std::uint8_t> "
                  "payload) noexcept {")
        self.emit(f"  Unpacked<{msg.name}> out{{}};")
        self.emit(f"  if (payload.size() != {msg.name}::kDlc) {{")
        self.emit("    out.result = CodecResult{CodecStatus::wrong_length, 0U};")
        self.emit("    return out;")
        self.emit("  }")
        if any(s.little_endian for s in payload):
            self.emit("  const std::uint64_t le = load_le_word(payload);")
        if any(not s.little_endian for s in payload):
            self.emit("  const std::uint64_t be = load_be_word(payload);")
        for index, sig in enumerate(payload):
            member = f"out.msg.{member_name(self.net, sig)}"
            word = "le" if sig.little_endian else "be"
            where = f"{word}, {sig.word_shift()}U, {sig.length}U"
            self.emit("  {")
            if sig.signed:
                self.emit(f"    const std::int64_t raw = extract_signed({where});")
                check = f"check_raw(raw, {cpp_int64(sig.raw_min)}, {cpp_int64(sig.raw_max)})"
            else:
                self.emit(f"    const std::uint64_t raw = extract_unsigned({where});")
                check = (f"check_raw_unsigned(raw, {cpp_uint64(sig.raw_min)}, "
                         f"{cpp_uint64(sig.raw_max)})")
            if sig.kind == "scaled":
                raw = "raw" if sig.signed else "static_cast<std::int64_t>(raw)"
                self.emit(f"    out.result.note({check}, {index}U);")
                self.emit(f"    {member} = decode_scaled({raw}, {cpp_double(sig.scale)}, "
                          f"{cpp_double(sig.offset)});")
            elif sig.kind == "integer":
                self.emit(f"    out.result.note({check}, {index}U);")
                self.emit(f"    {member} = static_cast<{self.field_type(sig)}>(raw);")
            else:
                underlying = integer_type(sig.length, sig.signed)
                self.emit(f"    const auto value = static_cast<{sig.name}>("
                          f"static_cast<{underlying}>(raw));")
                self.emit(f"    const bool good = {check} == SignalStatus::ok && is_listed(value);")
                self.emit(f"    out.result.note(good ? SignalStatus::ok : SignalStatus::out_of_range, "
                          f"{index}U);")
                self.emit(f"    {member} = value;")
            self.emit("  }")
        self.emit("  return out;")
        self.emit("}")
        self.emit()

    def emit_reflection(self, msg: Message) -> None:
        payload = msg.payload_signals
        maybe = "" if payload else "[[maybe_unused]] "
        self.emit("/// Sets payload signal `index` (into kSignals) from a physical value, without range")
        self.emit("/// checks (pack() does those). Integer and enum signals need an integral value that")
        self.emit("/// fits the field type. Returns false for a bad index or value. For tools and tests.")
        self.emit(f"[[nodiscard]] inline bool set_signal({maybe}{msg.name}& msg, "
                  f"{maybe}std::size_t index,")
        self.emit(f"                                     {maybe}double physical) noexcept {{")
        if payload:
            self.emit("  switch (index) {")
            for index, sig in enumerate(payload):
                member = f"msg.{member_name(self.net, sig)}"
                self.emit(f"    case {index}U: {{")
                if sig.kind == "scaled":
                    self.emit(f"      {member} = physical;")
                    self.emit("      return true;")
                elif sig.kind == "integer":
                    self.emit(f"      return assign_integral({member}, physical);")
                else:
                    underlying = integer_type(sig.length, sig.signed)
                    self.emit(f"      {underlying} raw = 0;")
                    self.emit("      if (!assign_integral(raw, physical)) {")
                    self.emit("        return false;")
                    self.emit("      }")
                    self.emit(f"      {member} = static_cast<{sig.name}>(raw);")
                    self.emit("      return true;")
                self.emit("    }")
            self.emit("    default:")
            self.emit("      return false;")
            self.emit("  }")
        else:
            self.emit("  return false;")
        self.emit("}")
        self.emit()
        self.emit("/// Physical value of payload signal `index` (enum: its raw value); NaN for a bad index.")
        self.emit(f"[[nodiscard]] inline double get_signal({maybe}const {msg.name}& msg, "
                  f"{maybe}std::size_t index) noexcept {{")
        if payload:
            self.emit("  switch (index) {")
            for index, sig in enumerate(payload):
                member = f"msg.{member_name(self.net, sig)}"
                self.emit(f"    case {index}U:")
                if sig.kind == "scaled":
                    self.emit(f"      return {member};")
                elif sig.kind == "integer":
                    self.emit(f"      return static_cast<double>({member});")
                else:
                    underlying = integer_type(sig.length, sig.signed)
                    self.emit(f"      return static_cast<double>(static_cast<{underlying}>({member}));")
            self.emit("    default:")
            self.emit("      return std::numeric_limits<double>::quiet_NaN();")
            self.emit("  }")
        else:
            self.emit("  return std::numeric_limits<double>::quiet_NaN();")
        self.emit("}")
        self.emit()

    def emit_catalogue(self) -> None:
        msgs = self.net.messages
        self.emit("/// Every message of the DBC, in file order (for generic code: dispatch, tools, tests).")
        self.emit(f"using MessageTypes = std::tuple<{', '.join(m.name for m in msgs)}>;")
        self.emit()
        self.emit(f"inline constexpr std::array<std::uint32_t, {len(msgs)}> kMessageIds{{"
                  + ", ".join(f"{m.name}::kId" for m in msgs) + "};")
        self.emit()
        self.emit("/// True if `id` belongs to a message of this DBC; a frame with any other ID is")
        self.emit("/// foreign and must be rejected and counted. O(number of messages).")
        self.emit("[[nodiscard]] constexpr bool is_known_id(std::uint32_t id) noexcept {")
        self.emit("  for (const std::uint32_t known : kMessageIds) {")
        self.emit("    if (known == id) {")
        self.emit("      return true;")
        self.emit("    }")
        self.emit("  }")
        self.emit("  return false;")
        self.emit("}")
        self.emit()


# --------------------------------------------------------------------------------------------
# Bus load (classical CAN, 11-bit ID)

NOMINAL_OVERHEAD_BITS = 44   # SOF, ID, RTR, IDE, r0, DLC, CRC15, delimiters, ACK, EOF
INTERFRAME_BITS = 3          # intermission
STUFFED_OVERHEAD_BITS = 34   # the part of the frame that bit stuffing applies to, without data


def nominal_bits(dlc: int) -> int:
    return NOMINAL_OVERHEAD_BITS + 8 * dlc + INTERFRAME_BITS


def worst_stuff_bits(dlc: int) -> int:
    return (STUFFED_OVERHEAD_BITS + 8 * dlc - 1) // 4


@dataclass
class LoadRow:
    msg: Message
    cycle_ms: int
    frames_per_s: Fraction
    nominal: int
    stuff: int
    lockstep_only: bool

    @property
    def worst(self) -> int:
        return self.nominal + self.stuff


@dataclass
class BusLoad:
    bitrate: int
    rows: list[LoadRow]

    def bits_per_s(self, lockstep: bool, worst: bool) -> Fraction:
        return sum((r.frames_per_s * (r.worst if worst else r.nominal) for r in self.rows
                    if lockstep or not r.lockstep_only), Fraction(0))

    def percent(self, lockstep: bool, worst: bool) -> Fraction:
        return self.bits_per_s(lockstep, worst) * 100 / self.bitrate


def bus_load(net: Network) -> BusLoad:
    bitrate = int(net.network_attribute("Baudrate") or 1_000_000)
    rows = []
    for msg in net.messages:
        cycle = int(net.attribute(msg, "GenMsgCycleTime"))
        rows.append(LoadRow(msg, cycle, Fraction(1000, cycle), nominal_bits(msg.dlc),
                            worst_stuff_bits(msg.dlc),
                            net.attribute(msg, "HilLockstepOnly") == "Yes"))
    return BusLoad(bitrate, rows)


def fmt(value: Fraction, places: int = 2) -> str:
    return f"{float(value):.{places}f}"


def bus_load_markdown(net: Network) -> str:
    load = bus_load(net)
    lines = [
        f"Bit rate {load.bitrate // 1000} kbit/s. Bits per frame: nominal = 44 + 8·DLC + 3 "
        "(intermission); worst-case stuff bits = floor((34 + 8·DLC − 1) / 4).",
        "",
        "| ID | Message | DLC | Cycle [ms] | Frames/s | Nominal bits | Stuff bits (worst) "
        "| Worst-case bits | Worst-case kbit/s | Real-time mode | Lockstep mode |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|:---:|:---:|",
    ]
    for r in load.rows:
        kbit = r.frames_per_s * r.worst / 1000
        lines.append(
            f"| 0x{r.msg.can_id:03X} | {r.msg.name} | {r.msg.dlc} | {r.cycle_ms} | "
            f"{fmt(r.frames_per_s, 0)} | {r.nominal} | {r.stuff} | {r.worst} | {fmt(kbit, 1)} | "
            f"{'—' if r.lockstep_only else 'yes'} | yes |")
    realtime_nominal = load.percent(False, False)
    realtime_worst = load.percent(False, True)
    lockstep_nominal = load.percent(True, False)
    lockstep_worst = load.percent(True, True)
    speedup = 100 / lockstep_worst
    lines += [
        "",
        "| Mode | Nominal load | Worst-case load (stuffing) | Target |",
        "|---|---:|---:|---:|",
        f"| Real-time (no SYNC) | {fmt(realtime_nominal)} % | **{fmt(realtime_worst)} %** | ≤ 40 % |",
        f"| Lockstep, per simulated second at 1× real time | {fmt(lockstep_nominal)} % | "
        f"{fmt(lockstep_worst)} % | — |",
        "",
        f"On a physical {load.bitrate // 1000} kbit/s bus, lockstep could run at most "
        f"{fmt(speedup)}× faster than real time (worst case); on vcan there is no bit-rate limit.",
    ]
    return "\n".join(lines)


def bus_load_text(net: Network) -> str:
    load = bus_load(net)
    header = (f"{'ID':>5}  {'message':<18} {'DLC':>3} {'cycle_ms':>8} {'frames/s':>8} "
              f"{'nominal':>7} {'stuff':>5} {'worst':>5} {'kbit/s':>8}  modes")
    lines = [f"bus load at {load.bitrate} bit/s (classical CAN, 11-bit IDs)", header]
    for r in load.rows:
        kbit = r.frames_per_s * r.worst / 1000
        modes = "lockstep" if r.lockstep_only else "real-time, lockstep"
        lines.append(f"0x{r.msg.can_id:03X}  {r.msg.name:<18} {r.msg.dlc:>3} {r.cycle_ms:>8} "
                     f"{fmt(r.frames_per_s, 0):>8} {r.nominal:>7} {r.stuff:>5} {r.worst:>5} "
                     f"{fmt(kbit, 1):>8}  {modes}")
    lines.append(f"real-time mode: nominal {fmt(load.percent(False, False))} %, "
                 f"worst case {fmt(load.percent(False, True))} %")
    lines.append(f"lockstep mode (per simulated second at 1x): nominal "
                 f"{fmt(load.percent(True, False))} %, worst case {fmt(load.percent(True, True))} %")
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------
# Doc tables

def frame_table_markdown(net: Network) -> str:
    lines = [
        "| ID | Message | DLC | Cycle [ms] | Sender → receivers | E2E data ID | Payload signals |",
        "|---|---|---:|---:|---|---|---|",
    ]
    for msg in net.messages:
        cycle = int(net.attribute(msg, "GenMsgCycleTime"))
        note = " (lockstep only)" if net.attribute(msg, "HilLockstepOnly") == "Yes" else ""
        signals = ", ".join(s.name for s in msg.payload_signals) or "—"
        lines.append(f"| 0x{msg.can_id:03X} | {msg.name} | {msg.dlc} | {cycle}{note} | "
                     f"{msg.sender} → {', '.join(msg.receivers)} | "
                     f"0x{int(net.attribute(msg, 'E2EDataID')):04X} | {signals} |")
    lines += [
        "",
        "| Message | Signal | Bits | Byte order | Type | Scale | Offset | Min | Max | Unit |",
        "|---|---|---|---|---|---:|---:|---:|---:|---|",
    ]
    for msg in net.messages:
        for sig in msg.signals:
            bits = sorted(sig.frame_bits())
            span = f"{bits[0]}..{bits[-1]}" if len(bits) > 1 else f"{bits[0]}"
            kind = {"enum": "enum", "integer": "int", "scaled": "scaled"}[sig.kind]
            type_text = f"{'s' if sig.signed else 'u'}{sig.length} {kind}"
            lo = decimal(sig.raw_min * sig.scale + sig.offset)
            hi = decimal(sig.raw_max * sig.scale + sig.offset)
            lines.append(f"| {msg.name} | {sig.name} | {span} | "
                         f"{'Intel' if sig.little_endian else 'Motorola'} | {type_text} | "
                         f"{decimal(sig.scale)} | {decimal(sig.offset)} | {lo} | {hi} | "
                         f"{sig.unit or '—'} |")
    return "\n".join(lines)


def value_tables_markdown(net: Network) -> str:
    lines = []
    done: set[str] = set()
    for msg in net.messages:
        for sig in msg.payload_signals:
            if not sig.values or sig.name in done:
                continue
            done.add(sig.name)
            users = ", ".join(f"{m.name}.{s.name}" for m in net.messages
                              for s in m.payload_signals if s.name == sig.name)
            lines.append(f"`{sig.name}` ({users}): " + ", ".join(
                f"{value} `{name}`" for value, name in sorted(sig.values.items())) + ".")
            lines.append("")
    return "\n".join(lines).rstrip()


GENERATED_SECTIONS = {
    "frame-table": frame_table_markdown,
    "value-tables": value_tables_markdown,
    "bus-load": bus_load_markdown,
}


def _section_re(name: str) -> re.Pattern[str]:
    return re.compile(rf"(<!-- BEGIN GENERATED: {re.escape(name)} [^>]*-->\n)(.*?)"
                      rf"(<!-- END GENERATED: {re.escape(name)} -->)", re.S)


def check_or_update_doc(net: Network, doc: Path, update: bool) -> list[str]:
    text = doc.read_text(encoding="utf-8")
    problems = []
    for name, render in GENERATED_SECTIONS.items():
        pattern = _section_re(name)
        match = pattern.search(text)
        if match is None:
            problems.append(f"{doc}: error: no generated section '{name}' "
                            f"(<!-- BEGIN GENERATED: {name} ... --> ... "
                            f"<!-- END GENERATED: {name} -->)")
            continue
        wanted = render(net) + "\n"
        if match.group(2) != wanted:
            if update:
                text = text[:match.start(2)] + wanted + text[match.end(2):]
            else:
                line = text.count("\n", 0, match.start(2)) + 1
                problems.append(f"{doc}:{line}: error: section '{name}' is out of date with "
                                f"{net.path}; run dbc_codegen.py {net.path} --update-doc {doc}")
    if update:
        doc.write_text(text, encoding="utf-8")
    for msg in net.messages:
        for sig in msg.payload_signals:
            for name in sig.values.values():
                pattern = rf"\|\s*\d+\s*\|\s*`{re.escape(name)}`\s*\|"
                if sig.name == "FaultCode" and not re.search(pattern, text):
                    problems.append(f"{doc}: error: fault code `{name}` has no row "
                                    f"'| <value> | `{name}` | ...' in the reaction table")
    return sorted(set(problems))


# --------------------------------------------------------------------------------------------

def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dbc", type=Path)
    parser.add_argument("--header", type=Path, help="write the C++ codec header here")
    parser.add_argument("--namespace", default="hal::protocol", help="C++ namespace of the codec")
    parser.add_argument("--bus-load", action="store_true", help="print the bus-load table")
    parser.add_argument("--markdown", action="store_true", help="bus-load table as markdown")
    parser.add_argument("--max-load-percent", type=float,
                        help="fail if the real-time worst-case load exceeds this")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--check-doc", type=Path, help="fail if the doc's generated parts are stale")
    group.add_argument("--update-doc", type=Path, help="rewrite the doc's generated parts")
    args = parser.parse_args(argv)
    if not re.fullmatch(r"[A-Za-z_]\w*(::[A-Za-z_]\w*)*", args.namespace):
        parser.error(f"bad namespace {args.namespace!r}")

    try:
        net = parse_dbc(args.dbc)
    except (DbcError, OSError) as error:
        print(error, file=sys.stderr)
        return 2

    status = 0
    if args.header:
        args.header.parent.mkdir(parents=True, exist_ok=True)
        try:
            args.header.write_text(CppWriter(net, args.namespace).header(), encoding="utf-8")
        except DbcError as error:
            print(error, file=sys.stderr)
            return 2
    if args.bus_load or args.max_load_percent is not None:
        print(bus_load_markdown(net) if args.markdown else bus_load_text(net))
    if args.max_load_percent is not None:
        worst = bus_load(net).percent(lockstep=False, worst=True)
        if worst > Fraction(args.max_load_percent):
            print(f"{args.dbc}: error: real-time worst-case bus load {fmt(worst)} % exceeds "
                  f"{args.max_load_percent} %", file=sys.stderr)
            status = 1
    doc = args.check_doc or args.update_doc
    if doc:
        problems = check_or_update_doc(net, doc, update=args.update_doc is not None)
        for problem in problems:
            print(problem, file=sys.stderr)
        if problems:
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
