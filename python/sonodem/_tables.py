"""Tables between pandas and the C++ library, which reads them as `sonodem pairs` reads CSV text."""
import math
import numbers


def cell_text(value):
    """A cell as the CSV text that parses back to the same value (floats round-trip exactly)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, (bool,)) or type(value).__name__ == "bool_":
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    return str(value)


def to_text(table):
    """(header, rows) of text from a DataFrame or a dict of equal-length columns."""
    import pandas as pd  # imported when first needed: `import sonodem` stays quick
    frame = table if isinstance(table, pd.DataFrame) else pd.DataFrame(table)
    header = [str(c) for c in frame.columns]
    rows = [[cell_text(v) for v in row] for row in frame.itertuples(index=False, name=None)]
    return frame, header, rows


def numeric(texts):
    """A column of %.4f texts ("" = missing) as floats with NaN."""
    import pandas as pd
    return pd.Series([float(t) if t else math.nan for t in texts], dtype="float64")
