"""S-expression reader for PDDL files that remembers where everything was.

Every symbol and every list carries its line and column, so that the parser
can point at the exact place of a problem. Names are lower-cased here (PDDL is
case-insensitive). Two tokenisation quirks of real benchmark files are
repaired with a warning: ``? g`` (a space after ``?``) and text after the
first complete form (an extra ``)`` or a stray section).
"""
from __future__ import annotations

import os
import re
from typing import Union

from ..errors import CasplanError, warn
from ..record import record


def _where(node: "Node") -> str:
    """``file:line:col`` of a symbol or list, as messages show it."""
    return f"{node.file}:{node.line}:{node.col}"


@record(frozen=True, slots=True)
class Sym:
    """A symbol (name, variable, keyword or number) with its position."""
    text: str
    file: str
    line: int
    col: int

    where = property(_where)

    def __str__(self) -> str:
        return self.text


@record(frozen=True, slots=True)
class SList:
    """A parenthesised list; ``line``/``col`` are those of its ``(``."""
    items: tuple["Node", ...]
    file: str
    line: int
    col: int

    where = property(_where)

    def __len__(self) -> int:
        return len(self.items)

    def __getitem__(self, index):
        return self.items[index]

    def __iter__(self):
        return iter(self.items)

    def __str__(self) -> str:
        return "(" + " ".join(map(str, self.items)) + ")"


Node = Union[Sym, SList]

# white space between the tokens is skipped by the search
_TOKEN = re.compile(r";[^\n]*|[()]|[^\s();]+")

# Real domains nest a few dozen lists deep; the parser and the grounder recurse
# once per level, and past a few hundred levels Python's stack would overflow.
MAX_DEPTH = 200
# Messages quote names, and the "did you mean" hint compares them: no real
# name comes near this length.
MAX_NAME = 1000


@record(frozen=True, slots=True)
class Document:
    """The first complete form of a file and the complete forms after it."""
    form: SList
    trailing: tuple[SList, ...]


def tokenize(text: str, file: str) -> list[Sym]:
    """Lower-cased tokens without whitespace and comments, then an end-of-file
    marker (text ``""``); ``? g`` becomes ``?g``."""
    tokens: list[Sym] = []
    joined_warned = False
    line, line_start, last = 1, 0, 0      # tokens come in order: lines are counted on
    for m in _TOKEN.finditer(text):
        word = m.group()
        if word[0] == ";":
            continue
        start = m.start()
        newlines = text.count("\n", last, start)
        if newlines:
            line += newlines
            line_start = text.rindex("\n", last, start) + 1
        last = start
        if tokens and tokens[-1].text == "?" and word not in ("(", ")"):
            prev = tokens.pop()
            if not joined_warned:
                warn(f"space after '?' in '? {word}': read as '?{word.lower()}'", prev.where)
                joined_warned = True
            tokens.append(Sym("?" + word.lower(), file, prev.line, prev.col))
            continue
        if len(word) > MAX_NAME:
            raise CasplanError(f"a name of {len(word)} characters: casplan reads names of up "
                               f"to {MAX_NAME}", f"{file}:{line}:{start - line_start + 1}")
        tokens.append(Sym(word.lower(), file, line, start - line_start + 1))
    end = len(text)
    tokens.append(Sym("", file, line + text.count("\n", last, end),
                      end - text.rfind("\n", 0, end)))
    return tokens


def _read_list(tokens: list[Sym], i: int) -> tuple[SList, int]:
    """The list whose ``(`` is ``tokens[i]``, and the index after its ``)``."""
    stack: list[tuple[Sym, list[Node]]] = [(tokens[i], [])]
    i += 1
    while tokens[i].text:
        tok = tokens[i]
        i += 1
        if tok.text == "(":
            if len(stack) == MAX_DEPTH:
                raise CasplanError(f"lists nested more than {MAX_DEPTH} deep: casplan reads "
                                   f"no deeper", tok.where)
            stack.append((tok, []))
        elif tok.text == ")":
            opener, items = stack.pop()
            node = SList(tuple(items), opener.file, opener.line, opener.col)
            if not stack:
                return node, i
            stack[-1][1].append(node)
        else:
            stack[-1][1].append(tok)
    opener = stack[-1][0]
    raise CasplanError(
        f"expected ')' to close '(' opened at {opener.line}:{opener.col}, found end of file",
        tokens[i].where)


def read_text(text: str, file: str) -> Document:
    """Read the first complete form of ``text``; complete forms after it are kept,
    anything else after it is ignored with a warning."""
    tokens = tokenize(text, file)
    first = tokens[0]
    if not first.text:
        raise CasplanError("empty file: expected '(define ...)'", f"{file}:1:1")
    if first.text != "(":
        raise CasplanError(f"expected '(define ...)' at the start of the file, found '{first.text}'",
                           first.where)
    form, i = _read_list(tokens, 0)
    trailing: list[SList] = []
    while tokens[i].text == "(":
        try:
            node, i = _read_list(tokens, i)
        except CasplanError:
            break
        trailing.append(node)
    if tokens[i].text:
        warn(f"'{tokens[i].text}' after the end of the (define ...) form is ignored", tokens[i].where)
    return Document(form, tuple(trailing))


# far beyond any real domain or problem (or plan); a stream such as /dev/zero
# or /dev/urandom must not be read into memory to the end
MAX_FILE_BYTES = 64 * 2**20
_CHUNK = 2**20


def read_source(path: str, what: str = "file") -> str:
    """The text of the file at ``path`` (``what`` names it in errors): a
    missing, unreadable, binary or too large file is a CasplanError at ``path``;
    a UTF-8 byte-order mark is dropped; a file that is not UTF-8 is read as
    Latin-1, with a warning at its first such byte."""
    shown = shown_path(path)
    if not str(path):
        raise CasplanError(f"the name of {what} is empty: expected a file name")
    chunks: list[bytes] = []
    size = 0
    try:
        with open(path, "rb") as file:
            while chunk := file.read(_CHUNK):
                if b"\0" in chunk:
                    data = b"".join(chunks) + chunk
                    line, col = _byte_position(data, data.index(b"\0"))
                    raise CasplanError("binary file (a NUL byte here): expected text",
                                       f"{shown}:{line}:{col}")
                size += len(chunk)
                if size > MAX_FILE_BYTES:
                    raise CasplanError(f"larger than {MAX_FILE_BYTES // 2**20} MB: casplan "
                                       f"reads files up to that size", shown)
                chunks.append(chunk)
    except OSError as exc:
        raise CasplanError(f"cannot read {what}: {exc.strerror or exc}", shown) from None
    data = b"".join(chunks)
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line, col = _byte_position(data, exc.start)
        warn(f"not UTF-8 (byte 0x{data[exc.start]:02x}): the file is read as Latin-1",
             f"{shown}:{line}:{col}")
        return data.decode("latin-1")


def shown_path(path: str | os.PathLike) -> str:
    """``path`` as messages show it: quoted where it has white space at an end or
    a character that cannot be seen (' ', 'plan\\n.txt')."""
    text = os.fspath(path)
    return text if text and text == text.strip() and text.isprintable() else repr(text)


def _byte_position(data: bytes, offset: int) -> tuple[int, int]:
    """The 1-based line and column (in bytes) of ``offset`` in ``data``."""
    line_start = data.rfind(b"\n", 0, offset) + 1
    return data.count(b"\n", 0, offset) + 1, offset - line_start + 1


def read_file(path: str, what: str = "file") -> Document:
    """Read a PDDL file; a missing or unreadable file is a CasplanError at ``path``
    (``what`` names it: "the domain", "the problem")."""
    return read_text(read_source(path, what), shown_path(path))
