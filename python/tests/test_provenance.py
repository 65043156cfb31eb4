"""Figure metadata carries the provenance (granlift_figures/provenance.py)."""
import json
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from granlift_figures.provenance import figure_metadata, label  # noqa: E402

PROV = {"run": [{"version": "0.1.0", "git_commit": "a" * 40, "git_dirty": False},
                {"version": "0.1.0", "git_commit": "b" * 40, "git_dirty": True}],
        "figure": {"version": "0.1.0", "git_commit": "a" * 40}}


class FigureMetadata(unittest.TestCase):
    def test_png_pdf_svg(self):
        png = figure_metadata("png", "t", "runs/x", PROV, "sw")
        self.assertEqual(json.loads(png["Description"]), PROV)
        self.assertEqual(png["Software"], "sw")
        pdf = figure_metadata("pdf", "t", "runs/x", PROV)
        self.assertEqual(json.loads(pdf["Subject"]), PROV)
        self.assertEqual(pdf["Keywords"], "a" * 40 + " " + "b" * 40)  # each commit once
        self.assertIn("Description", figure_metadata("svg", "t", "runs/x", PROV))

    def test_label(self):
        self.assertEqual(label(PROV["run"][1]), "granlift 0.1.0 (bbbbbbbbbbbb, dirty)")
        self.assertEqual(label({}), "granlift ? (unknown)")


if __name__ == "__main__":
    unittest.main()
