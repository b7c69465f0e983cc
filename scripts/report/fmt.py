"""The one number format of the report (stated on the page): integers as they are, every other number
with 4 significant digits (Python's format(x, '.4g')), null (an absent fact) as an em dash."""
import html

NULL = "\u2014"
RULE = ("Integers are printed as they are; every other number with 4 significant digits "
        "(format '.4g'); an absent fact (null) as \u2014.")


def num(v):
    if v is None:
        return NULL
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    return format(v, ".4g")


def esc(s):
    return html.escape("" if s is None else str(s), quote=True)


def td(v, key=None, cls=None):
    """A table cell; key (the summary.json path) lets the browser test find it: data-key="a.b.c"."""
    attrs = ""
    if key is not None:
        attrs += f' data-key="{esc(key)}"'
    if cls:
        attrs += f' class="{esc(cls)}"'
    text = num(v) if v is None or isinstance(v, (int, float)) else esc(v)
    return f"<td{attrs}>{text}</td>"
