"""Figure-file metadata carrying provenance (docs/provenance.md): PNG text
chunks (Title, Software, Source, Description = the provenance JSON), PDF
info (Title, Creator, Subject = the JSON, Keywords = the commits), SVG
Title/Description."""
import json


def label(p):
    """'granlift 0.1.0 (3f2a9c1d0e4b, dirty)' of one provenance object."""
    c = p.get("git_commit") or "unknown"
    dirty = ", dirty" if p.get("git_dirty") else ""
    return "granlift %s (%s%s)" % (p.get("version", "?"), c[:12], dirty)


def _commits(obj):
    """Every git_commit inside a provenance document."""
    out = []
    if isinstance(obj, dict):
        if isinstance(obj.get("git_commit"), str):
            out.append(obj["git_commit"])
        for v in obj.values():
            out.extend(_commits(v))
    elif isinstance(obj, list):
        for v in obj:
            out.extend(_commits(v))
    return out


def figure_metadata(fmt, title, source, provenance, software="granlift"):
    """matplotlib savefig(metadata=...) for `fmt` (png, pdf, svg)."""
    text = json.dumps(provenance, sort_keys=True)
    if fmt == "png":
        return {"Title": title, "Software": software, "Source": source, "Description": text}
    if fmt == "pdf":
        return {"Title": title, "Creator": software, "Subject": text,
                "Keywords": " ".join(dict.fromkeys(_commits(provenance)))}
    return {"Title": title, "Description": text}
