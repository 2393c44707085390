// SPDX-License-Identifier: MIT
// The campaign's run store opened in-process: what a failed open leaves behind.

#include <doctest/doctest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "store.hpp"

namespace {

namespace fs = std::filesystem;
using tilth::calibration::campaign::RunStore;
using tilth::calibration::campaign::StoredRun;
using tilth::calibration::campaign::StoreError;

std::string open_error(const fs::path& file) {
  try {
    const RunStore store(file);
  } catch (const StoreError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_SUITE("store") {
  TEST_CASE("a store that fails to open lets its lock go") {
    const fs::path dir = fs::path(TILTH_CAMPAIGN_TEST_WORK) / "store-not-a-database";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path file = dir / "runs.sqlite";
    std::ofstream(file) << "these are not the runs of a campaign, but a text file of the same name\n";
    const std::string first = open_error(file);
    CHECK_MESSAGE(first.find("not a database") != std::string::npos, first);
    // A lock kept by the failed open would make the second open report another process.
    const std::string second = open_error(file);
    CHECK_MESSAGE(second.find("not a database") != std::string::npos, second);
    CHECK(second.find("another tilth-calibrate") == std::string::npos);
  }

  TEST_CASE("a store opened and closed can be opened again, and holds its campaign's name") {
    const fs::path dir = fs::path(TILTH_CAMPAIGN_TEST_WORK) / "store-reopen";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path file = dir / "runs.sqlite";
    {
      RunStore store(file);
      store.claim_campaign("tiny");
      CHECK(open_error(file).find("another tilth-calibrate is using this run store") != std::string::npos);
    }
    RunStore again(file);
    CHECK_NOTHROW(again.claim_campaign("tiny"));
    CHECK_THROWS_AS(again.claim_campaign("other"), StoreError);
  }

  TEST_CASE("each finished run records the build that made it; older stores gain the column") {
    const fs::path dir = fs::path(TILTH_CAMPAIGN_TEST_WORK) / "store-build";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path file = dir / "runs.sqlite";
    // A store as written before runs recorded their build: the same table without the column.
    {
      sqlite3* db = nullptr;
      REQUIRE(sqlite3_open(file.c_str(), &db) == SQLITE_OK);
      const char* old_schema =
          "CREATE TABLE runs (run_key TEXT PRIMARY KEY, stage TEXT NOT NULL, label TEXT NOT NULL, experiment TEXT NOT NULL,"
          " parameters TEXT NOT NULL, scene_hash TEXT NOT NULL, seed INTEGER NOT NULL,"
          " status TEXT NOT NULL CHECK (status IN ('queued','running','done','failed')),"
          " observables TEXT NOT NULL DEFAULT '', message TEXT NOT NULL DEFAULT '',"
          " attempts INTEGER NOT NULL DEFAULT 0, wall_seconds REAL NOT NULL DEFAULT 0,"
          " queued_at REAL, started_at REAL, finished_at REAL);"
          "INSERT INTO runs (run_key, stage, label, experiment, parameters, scene_hash, seed, status, observables, attempts)"
          " VALUES ('old/1', 'screening', 'screening run 1', 'repose-funnel', '', 'old', 1, 'done', 'x', 1);";
      REQUIRE(sqlite3_exec(db, old_schema, nullptr, nullptr, nullptr) == SQLITE_OK);
      sqlite3_close(db);
    }
    {
      RunStore store(file, "tilth test build A");
      StoredRun run;
      run.run_key = "new/2";
      run.stage = "screening";
      run.label = "screening run 2";
      run.experiment = "repose-funnel";
      run.scene_hash = "new";
      run.seed = 2;
      store.enqueue(run);
      store.mark_running("new/2");
      store.mark_done("new/2", "observables", 1.5);
    }
    RunStore reopened(file, "tilth test build B");
    const auto runs = reopened.all();
    REQUIRE(runs.size() == 2);
    CHECK(runs[0].run_key == "old/1");
    CHECK(runs[0].build.empty());
    CHECK(runs[0].observables == "x");
    CHECK(runs[1].build == "tilth test build A");  // not rewritten by a later build that only reads it
  }
}
