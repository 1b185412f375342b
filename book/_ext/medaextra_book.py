"""Local Sphinx extension of the book: one fix to what the page templates include.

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


def setup(app):
    app.connect("html-page-context", _dedupe_scripts, priority=100)  # before any handler that ends the event
    return {"parallel_read_safe": True, "parallel_write_safe": True}
