"""A strict RFC 4180 reader that keeps the line and column (1-based) where every field starts, so a
bad cell is named file:line:col. Quoted fields may hold commas, doubled quotes and line breaks."""
from .errors import InputError


def read(path):
    """Returns a list of records; each record is a list of (text, line, col, quoted)."""
    try:
        with open(path, encoding="utf-8", newline="") as f:
            text = f.read()
    except OSError as e:
        raise InputError(path, None, None, None, f"cannot read: {e.strerror}")
    except UnicodeDecodeError as e:
        raise InputError(path, None, None, None, f"not UTF-8 ({e.reason})")
    records, record = [], []
    i, n, line, line_start = 0, len(text), 1, 0
    while i < n:
        col = i - line_start + 1
        field_line = line
        if text[i] == '"':
            i += 1
            buf = []
            while True:
                if i >= n:
                    raise InputError(path, field_line, col, None, "unterminated quoted field")
                c = text[i]
                if c == '"':
                    if i + 1 < n and text[i + 1] == '"':
                        buf.append('"')
                        i += 2
                        continue
                    i += 1
                    break
                if c == "\n":
                    line, line_start = line + 1, i + 1
                buf.append(c)
                i += 1
            if i < n and text[i] not in ",\r\n":
                raise InputError(path, line, i - line_start + 1, None, "text after a closing quote")
            record.append(("".join(buf), field_line, col, True))
        else:
            j = i
            while j < n and text[j] not in ",\r\n":
                if text[j] == '"':
                    raise InputError(path, line, j - line_start + 1, None, "quote inside an unquoted field")
                j += 1
            record.append((text[i:j], field_line, col, False))
            i = j
        # i is at ',', a line end or the end of the text
        if i < n and text[i] == ",":
            i += 1
            if i >= n or text[i] in "\r\n":  # a trailing comma: one more empty field
                record.append(("", line, i - line_start + 1, False))
            else:
                continue
        if i < n and text[i] == "\r":
            i += 1
        if i < n and text[i] == "\n":
            i += 1
        records.append(record)
        record = []
        line, line_start = line + 1, i
    if record:
        records.append(record)
    return records
