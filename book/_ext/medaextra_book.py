"""Local Sphinx extension of the book: two fixes to what Jupyter Book 1 and MyST-NB write.

**Executed notebooks.** MyST-NB writes each page's notebook to ``_build/jupyter_execute/``; when the
outputs come from the Jupyter cache (an unchanged notebook in ``make book``, or one that nbval has just
run in ``make test``), it writes the source notebook without them, although the page shows them. Here
such a notebook is written again with the cached outputs merged in (:func:`_write_cached_outputs`), so
the copy beside the page is always the notebook as executed.

**Page scripts.**

Jupyter Book 1 runs sphinx-thebe's ``env-before-read-docs`` handler twice in a build, so every page got
its inline configuration script (``const THEBE_JS_URL = ...``) twice and the browser stopped at the
second with "Identifier 'THEBE_JS_URL' has already been declared" (found by the real-browser test).
Here each page's scripts are de-duplicated, keeping the first of identical entries (an inline script's
file name is None or empty, depending on who added it).
"""


def _dedupe_scripts(app, pagename, templatename, context, doctree):
    seen, kept = set(), []
    for script in context.get("script_files", []):
        attrs = getattr(script, "attributes", {}) or {}
        key = (getattr(script, "filename", str(script)) or "", tuple(sorted((k, str(v)) for k, v in attrs.items())))
        if key not in seen:
            seen.add(key)
            kept.append(script)
    if "script_files" in context:  # in place: it is the builder's list, which later handlers (MathJax) extend
        context["script_files"][:] = kept


def _write_cached_outputs(app, doctree) -> None:
    from pathlib import Path

    if app.env.mystnb_config.execution_mode != "cache":
        return
    source = Path(app.env.doc2path(app.env.docname))
    if source.suffix != ".ipynb":
        return
    import nbformat
    from jupyter_cache import get_cache

    nb = nbformat.read(str(source), as_version=4)
    try:
        _, merged = get_cache(app.env.mystnb_config.execution_cache_path).merge_match_into_notebook(nb)
    except KeyError:  # not in the cache: the notebook was executed, and MyST-NB wrote it with its outputs
        return
    target = Path(app.env.mystnb_config.output_folder).joinpath(*f"{app.env.docname}.ipynb".split("/"))
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(nbformat.writes(merged), encoding="utf-8")


def setup(app):
    app.connect("html-page-context", _dedupe_scripts, priority=100)  # before any handler that ends the event
    app.connect("doctree-read", _write_cached_outputs)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
