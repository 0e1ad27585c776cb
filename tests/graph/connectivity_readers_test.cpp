// The two connectivity readers (graph/src/connectivity_file.hpp): the On-Demand one reads the 90 real
// files to exactly the DOM reader's values; documents outside its plain format (unknown or repeated
// fields, or any error) go to the DOM reader, so Scan::parse reads them as before.
#include <gtest/gtest.h>

#include <avln/graph/io.hpp>
#include <avln/graph/scan_set.hpp>
#include <string>

#include "connectivity_file.hpp"
#include "test_data.hpp"

namespace {

using avln::graph::ConnectivityFile;

std::optional<ConnectivityFile> on_demand(const std::string& json) {
  static simdjson::ondemand::parser parser;
  std::string padded = json;
  padded.reserve(json.size() + simdjson::SIMDJSON_PADDING);
  return avln::graph::read_connectivity_on_demand(
      parser, simdjson::padded_string_view(padded.data(), padded.size(), padded.capacity()));
}

std::string first_real_file() {
  const auto dir = avln::test::data_dir() / "connectivity";
  return avln::graph::read_text_file(dir / (avln::graph::list_scans(dir).front() + "_connectivity.json"));
}

TEST(ConnectivityReaders, OnDemandReadsEveryRealFileAsTheDomReaderDoes) {
  AVLN_REQUIRE_DATA();
  const auto dir = avln::test::data_dir() / "connectivity";
  const auto names = avln::graph::list_scans(dir);
  ASSERT_EQ(names.size(), 90u);
  for (const auto& name : names) {
    const std::string json = avln::graph::read_text_file(dir / (name + "_connectivity.json"));
    const auto fast = on_demand(json);
    ASSERT_TRUE(fast.has_value()) << name << ": the plain format, read by the fast reader";
    EXPECT_TRUE(avln::graph::same_values(*fast, avln::graph::read_connectivity_dom(json, name))) << name;
  }
}

TEST(ConnectivityReaders, OtherLayoutsGoToTheDomReaderAndGiveTheSameScan) {
  AVLN_REQUIRE_DATA();
  const std::string json = first_real_file();
  const ConnectivityFile expected = avln::graph::read_connectivity_dom(json, "real");
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string out = json;
    out.replace(out.find(from), from.size(), to);
    return out;
  };
  // Spaces between the tokens: still the plain format.
  std::string spaced;
  for (const char c : json) spaced += c == ',' ? std::string(" ,\n ") : std::string(1, c);
  const auto fast = on_demand(spaced);
  ASSERT_TRUE(fast.has_value());
  EXPECT_TRUE(avln::graph::same_values(*fast, expected));
  // An unknown field, and a repeated one (the DOM reader takes the first): not the plain format.
  for (const std::string& variant : {replaced("\"image_id\"", "\"comment\":[1,{\"x\":null}],\"image_id\""),
                                     replaced("\"included\"", "\"included\":true,\"included\"")}) {
    EXPECT_FALSE(on_demand(variant).has_value());
    EXPECT_TRUE(avln::graph::same_values(avln::graph::read_connectivity_dom(variant, "variant"), expected));
    const auto scan = avln::graph::Scan::parse(variant, "variant", "variant");
    EXPECT_EQ(scan.size(), expected.ids.size());
  }
}

TEST(ConnectivityReaders, BadDocumentsAreLeftToTheDomReadersError) {
  AVLN_REQUIRE_DATA();
  const std::string json = first_real_file();
  for (const std::string& bad :
       {json.substr(0, json.size() / 2), json + "]", json + " x",
        std::string("[{\"image_id\":\"a\",\"pose\":[1],\"included\":true,\"unobstructed\":[false]}]"),
        std::string("[{\"image_id\":\"a\",\"pose\":[0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1],"
                    "\"included\":true,\"unobstructed\":[tru]}]")}) {
    EXPECT_FALSE(on_demand(bad).has_value()) << bad.substr(0, 80);
    EXPECT_THROW(avln::graph::read_connectivity_dom(bad, "bad"), avln::graph::Error);
  }
}

// Each number form where a plain On-Demand getter would differ from the DOM reader (found by the fuzz
// target): what the fast reader reads, the DOM reader reads to the same bits, and what the DOM reader
// refuses, the fast one refuses too.
TEST(ConnectivityReaders, NumbersAreReadAsTheDomReaderReadsThem) {
  for (const std::string number :
       {"-0", "-0.0", "0.1e1", "9007199254740993", "18446744073709551615", "1e-400", "1e308",
        "-388888888888888888888888888.55265", "123456789012345678901234", "-9223372036854775809",
        "18446744073709551616", "0.461489689566807288888888888888888888888888888888888888888888888888"}) {
    const std::string json = "[{\"image_id\":\"a\",\"pose\":[0,0,0," + number +
                             ",0,0,0,0,0,0,0,0,0,0,0,1],\"included\":true,\"unobstructed\":[false]}]";
    const auto fast = on_demand(json);
    try {
      const ConnectivityFile slow = avln::graph::read_connectivity_dom(json, "number");
      // The fast reader may leave a number to the DOM reader (more than 19 digits); what it reads, it
      // reads the same.
      if (fast) {
        EXPECT_TRUE(avln::graph::same_values(*fast, slow)) << number;
      }
    } catch (const avln::graph::Error&) {
      EXPECT_FALSE(fast.has_value()) << number << ": refused by the DOM reader, accepted by the fast one";
    }
  }
}

}  // namespace
