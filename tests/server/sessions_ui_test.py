"""API tests of what the dashboard's sessions views use (issue 15, part A): a session's tags and
notes (PATCH, strict, stored across a restart), the history as columns, and a data session's
summary that gives its upload's size, not its text.

Run: RULELAB=build/cli/rulelab RULELAB_SOURCE_DIR=. python3 tests/server/sessions_ui_test.py
"""

import json
import math
import os
import unittest

from support import SOURCE, Contract, Server

CONTRACT = Contract()
SLIPPERY = {"world": {"kind": "rules", "name": "slippery"}, "seed": 3}


class SessionsUiTest(unittest.TestCase):
    def setUp(self):
        self.server = Server()

    def tearDown(self):
        self.server.stop()

    def create(self, body=SLIPPERY):
        _, s = self.server.json("POST", "/api/v1/sessions", body, expect=201)
        return s["id"]

    def test_tags_and_notes_are_set_kept_and_survive_a_restart(self):
        sid = self.create()
        _, s = self.server.json("GET", f"/api/v1/sessions/{sid}", expect=200)
        self.assertEqual((s["tags"], s["notes"]), ([], ""))
        _, s = self.server.json("PATCH", f"/api/v1/sessions/{sid}", {"tags": ["baseline", "alpha 0.5"]}, expect=200)
        CONTRACT.validate("PATCH", "/api/v1/sessions/{id}", 200, s)
        _, s = self.server.json("PATCH", f"/api/v1/sessions/{sid}", {"notes": "first try"}, expect=200)
        self.assertEqual((s["tags"], s["notes"]), (["baseline", "alpha 0.5"], "first try"), "what a PATCH leaves out stays")
        _, listed = self.server.json("GET", "/api/v1/sessions", expect=200)
        self.assertEqual([x["tags"] for x in listed["sessions"] if x["id"] == sid], [["baseline", "alpha 0.5"]])
        self.server.stop()
        self.server = Server(db=self.server.db)
        _, s = self.server.json("GET", f"/api/v1/sessions/{sid}", expect=200)
        self.assertEqual((s["tags"], s["notes"]), (["baseline", "alpha 0.5"], "first try"))

    def test_a_bad_patch_names_what_is_wrong_and_changes_nothing(self):
        sid = self.create()
        self.server.json("PATCH", f"/api/v1/sessions/{sid}", {"tags": ["kept"], "notes": "kept"}, expect=200)
        cases = [
            ({"tags": "x"}, "tags"),
            ({"tags": ["ok", 3]}, "tags[1]"),
            ({"tags": ["ok", "bad/tag"]}, "tags[1]"),
            ({"tags": ["a", "a"]}, "tags[1]"),
            ({"tags": [""]}, "tags[0]"),
            ({"tags": ["x" * 33]}, "tags[0]"),
            ({"tags": [f"t{i}" for i in range(17)]}, "tags"),
            ({"notes": 5}, "notes"),
            ({"notes": "x" * 4001}, "notes"),
            ({"name": "renamed"}, "name"),
        ]
        for body, field in cases:
            status, _, content = self.server.request("PATCH", f"/api/v1/sessions/{sid}", body=body)
            self.assertEqual(status, 400, body)
            error = json.loads(content)["error"]
            self.assertEqual(error["field"], field, body)
            CONTRACT.validate("PATCH", "/api/v1/sessions/{id}", 400, json.loads(content))
        for raw in ("{}", "[]", "not json"):
            status, _, _ = self.server.request("PATCH", f"/api/v1/sessions/{sid}", raw=raw.encode())
            self.assertEqual(status, 400, raw)
        _, s = self.server.json("GET", f"/api/v1/sessions/{sid}", expect=200)
        self.assertEqual((s["tags"], s["notes"]), (["kept"], "kept"))
        status, _, _ = self.server.request("PATCH", "/api/v1/sessions/s999", body={"notes": "x"})
        self.assertEqual(status, 404)

    def test_history_columns_match_the_records(self):
        sid = self.create()
        self.server.json("POST", f"/api/v1/sessions/{sid}/steps", {"count": 1}, expect=200)
        for _ in range(11):
            self.server.json("POST", f"/api/v1/sessions/{sid}/steps", {}, expect=200)
        _, records = self.server.json("GET", f"/api/v1/sessions/{sid}/history", expect=200)
        _, cols = self.server.json("GET", f"/api/v1/sessions/{sid}/history?format=columns", expect=200)
        CONTRACT.validate("GET", "/api/v1/sessions/{id}/history", 200, cols)
        self.assertEqual(cols["count"], 12)
        for field in ("step", "score", "learn_ms", "experiences_seen", "experiences_stored", "rules", "outcome_probability"):
            want = [r[field] for r in records["history"]]
            got = cols["columns"][field]
            self.assertEqual(len(got), len(want), field)
            for a, b in zip(got, want):
                self.assertTrue(a == b or (a is not None and b is not None and math.isclose(a, b, rel_tol=1e-12)), (field, a, b))
        self.assertEqual(cols["columns"]["surprise"], [1 if r["surprise"] else 0 for r in records["history"]])
        _, some = self.server.json("GET", f"/api/v1/sessions/{sid}/history?format=columns&fields=step,rules&since=10", expect=200)
        self.assertEqual(sorted(some["columns"]), ["rules", "step"])
        self.assertEqual(some["columns"]["step"], [11, 12])
        for bad in ("bogus", "step,step", "step,,rules"):
            status, _, content = self.server.request("GET", f"/api/v1/sessions/{sid}/history?format=columns&fields={bad}")
            self.assertEqual(status, 400, bad)
            self.assertEqual(json.loads(content)["error"]["field"], "fields")

    def test_a_data_session_summary_gives_the_upload_size(self):
        with open(os.path.join(SOURCE, "data/libprada/desktop/symbols.dat")) as f:
            symbols = f.read()
        with open(os.path.join(SOURCE, "data/libprada/desktop/data.dat")) as f:
            experiences = f.read()
        _, s = self.server.json("POST", "/api/v1/sessions",
                                {"world": {"kind": "data", "symbols": symbols, "experiences": experiences}}, expect=201)
        CONTRACT.validate("POST", "/api/v1/sessions", 201, s)
        world = s["config"]["world"]
        self.assertNotIn("experiences", world)
        self.assertNotIn("symbols", world)
        self.assertEqual((world["symbols_bytes"], world["experiences_bytes"]), (len(symbols), len(experiences)))


if __name__ == "__main__":
    unittest.main()
