"""Shared by the report scripts: where `jamlab sweep` put a run of its results.csv."""


def run_name(row):
    """The run's directory name, as `jamlab sweep` makes it from the axis columns (those before
    status): key=value pairs, the key's last part, the value without quotes and with any
    character but letters, digits, '.' and '-' turned into '-' (src/sweep/sweep.cpp)."""
    parts = []
    for key in row:
        if key == "status":
            break
        value = "".join(c if c.isalnum() or c in ".-" else "-" for c in row[key] if c not in "'\"")
        parts.append(f"{key.split('.')[-1]}={value}")
    return "_".join(parts)
