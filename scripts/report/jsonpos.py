"""A strict JSON reader that remembers where every value and key sits (line, column, 1-based), so an
error about a missing key or a wrong type can name file:line:col. Values are plain Python objects
(dict, list, str, int, float, bool, None) exactly as json.loads gives them; duplicate keys are errors."""
import json.decoder
import json.scanner
import re

from .errors import InputError

_WS = re.compile(r"[ \t\n\r]*")


class Positions:
    """Maps a path tuple ('statistics', '1D', 'n') to (line, col) of its value."""

    def __init__(self, text):
        self._text = text
        self._line_starts = [0] + [m.end() for m in re.finditer("\n", text)]
        self.value = {}

    def linecol(self, offset):
        import bisect
        i = bisect.bisect_right(self._line_starts, offset) - 1
        return i + 1, offset - self._line_starts[i] + 1

    def of(self, path):
        """(line, col) of the value at path, or of the nearest enclosing value that exists."""
        path = tuple(path)
        while path not in self.value and path:
            path = path[:-1]
        return self.linecol(self.value.get(path, 0))


def load(path, text=None):
    if text is None:
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise InputError(path, None, None, None, f"cannot read: {e.strerror}")
        except UnicodeDecodeError as e:
            raise InputError(path, None, None, None, f"not UTF-8 ({e.reason})")
    pos = Positions(text)

    def fail(offset, reason):
        line, col = pos.linecol(offset)
        raise InputError(path, line, col, None, reason)

    def ws(i):
        return _WS.match(text, i).end()

    def value(i, p):
        i = ws(i)
        pos.value[p] = i
        if i >= len(text):
            fail(i, "unexpected end of file")
        c = text[i]
        if c == "{":
            obj, i = {}, ws(i + 1)
            if i < len(text) and text[i] == "}":
                return obj, i + 1
            while True:
                i = ws(i)
                if i >= len(text) or text[i] != '"':
                    fail(i, "expected a key in double quotes")
                key_at = i
                try:
                    key, i = json.decoder.scanstring(text, i + 1, True)
                except json.JSONDecodeError as e:
                    fail(e.pos, e.msg)
                if key in obj:
                    line, col = pos.linecol(key_at)
                    raise InputError(path, line, col, ".".join(map(str, p + (key,))), "duplicate key")
                i = ws(i)
                if i >= len(text) or text[i] != ":":
                    fail(i, "expected ':'")
                obj[key], i = value(i + 1, p + (key,))
                i = ws(i)
                if i < len(text) and text[i] == ",":
                    i += 1
                    continue
                if i < len(text) and text[i] == "}":
                    return obj, i + 1
                fail(i, "expected ',' or '}'")
        if c == "[":
            arr, i = [], ws(i + 1)
            if i < len(text) and text[i] == "]":
                return arr, i + 1
            while True:
                v, i = value(i, p + (len(arr),))
                arr.append(v)
                i = ws(i)
                if i < len(text) and text[i] == ",":
                    i += 1
                    continue
                if i < len(text) and text[i] == "]":
                    return arr, i + 1
                fail(i, "expected ',' or ']'")
        if c == '"':
            try:
                return json.decoder.scanstring(text, i + 1, True)
            except json.JSONDecodeError as e:
                fail(e.pos, e.msg)
        for word, v in (("true", True), ("false", False), ("null", None)):
            if text.startswith(word, i):
                return v, i + len(word)
        m = json.scanner.NUMBER_RE.match(text, i)
        if m:
            integer, frac, exp = m.groups()
            if frac or exp:
                return float(integer + (frac or "") + (exp or "")), m.end()
            return int(integer), m.end()
        fail(i, f"unexpected character {c!r}")

    root, end = value(0, ())
    end = ws(end)
    if end != len(text):
        fail(end, "extra data after the JSON value")
    return root, pos
