"""Every rule id a shipped rule set can put in a check (backend/starcal/standards/rulesets) has
words in both languages in frontend/enums.js, so no review or field page shows it as an id."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest
from starcal.standards.checker import list_rule_sets, load_rule_set

REPO = Path(__file__).resolve().parents[2]

SCRIPT = """
globalThis.localStorage = { getItem: () => null, setItem: () => {}, removeItem: () => {} };
globalThis.navigator = { language: "en", languages: ["en"] };
const i18n = await import(process.argv[1] + "/frontend/i18n.js");
const { ENUMS, label } = await import(process.argv[1] + "/frontend/enums.js");
const out = {};
for (const lang of ["en", "zh-CN"]) {
  i18n.setLanguage(lang);
  out[lang] = Object.fromEntries(JSON.parse(process.argv[2]).map((id) => [id, label("rule", id)]));
}
console.log(JSON.stringify({ known: ENUMS.rule, words: out }));
"""


def test_every_rule_id_has_words_in_both_languages():
    node = shutil.which("node")
    if node is None:
        pytest.fail("node is missing: the frontend checks need Node.js")
    ids = sorted({r.id for s in list_rule_sets() for r in load_rule_set(s["name"], s["grade"]).rules})
    assert "personal_equation_change_max" in ids and len(ids) >= 20
    proc = subprocess.run([node, "--input-type=module", "-e", SCRIPT, str(REPO), json.dumps(ids)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    got = json.loads(proc.stdout)
    assert set(ids) <= set(got["known"]), sorted(set(ids) - set(got["known"]))
    for lang, words in got["words"].items():
        raw = [i for i, w in words.items() if w == i or "_" in w]
        assert not raw, (lang, raw)
    assert got["words"]["zh-CN"]["personal_equation_change_max"] == "人仪差变动（上限）"
    assert got["words"]["en"]["groups_min"] == "groups at a point (min)"
