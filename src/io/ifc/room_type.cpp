// SPDX-License-Identifier: MIT
// Room types from IfcSpace names, English and German, to the keys of the requirements table
// (data/requirements/en12464-1.json).
#include <string>

#include "luxplan/io/ifc_reader.h"

namespace luxplan::io {
namespace {

struct Keyword {
  const char* word;  // lower case, umlauts spelt out (ü -> ue)
  const char* type;
};

// First match wins, so longer and more specific words come first.
constexpr Keyword kKeywords[] = {
    {"technical drawing", "office.technical_drawing"},
    {"home office", "residential.study"},
    {"arbeitszimmer", "residential.study"},
    {"buero", "residential.study"},
    {"study", "residential.study"},
    {"office", "office"},
    {"conference", "conference"},
    {"meeting", "conference"},
    {"besprechung", "conference"},
    {"reception", "reception"},
    {"empfang", "reception"},
    {"archive", "archive"},
    {"archiv", "archive"},
    {"classroom", "classroom"},
    {"klassenzimmer", "classroom"},
    {"canteen", "canteen"},
    {"kantine", "canteen"},
    {"corridor", "corridor"},
    {"stair", "stairs"},
    {"treppe", "stairs"},
    {"schlafzimmer", "residential.bedroom"},
    {"kinderzimmer", "residential.bedroom"},
    {"bedroom", "residential.bedroom"},
    {"schlafen", "residential.bedroom"},
    {"bathroom", "residential.bathroom"},
    {"badezimmer", "residential.bathroom"},
    {"toilet", "residential.bathroom"},
    {"dusche", "residential.bathroom"},
    {"shower", "residential.bathroom"},
    {"bath", "residential.bathroom"},
    {"bad", "residential.bathroom"},
    {"wc", "residential.bathroom"},
    {"kitchen", "residential.kitchen"},
    {"kueche", "residential.kitchen"},
    {"wohnzimmer", "residential.living"},
    {"wohnen", "residential.living"},
    {"living", "residential.living"},
    {"dining", "residential.living"},
    {"essen", "residential.living"},
    {"family", "residential.living"},
    {"lounge", "residential.living"},
    {"hallway", "residential.hallway"},
    {"foyer", "residential.hallway"},
    {"entry", "residential.hallway"},
    {"flur", "residential.hallway"},
    {"diele", "residential.hallway"},
    {"hall", "residential.hallway"},
    {"storage", "residential.storage"},
    {"utility", "residential.storage"},
    {"closet", "residential.storage"},
    {"laundry", "residential.storage"},
    {"mechanical", "residential.storage"},
    {"abstellraum", "residential.storage"},
    {"hauswirtschaft", "residential.storage"},
    {"technik", "residential.storage"},
    {"keller", "residential.storage"},
};

// Lower case with German umlauts and ß spelt out, so "Küche", "KUECHE" and "kueche" match.
std::string fold(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == 0xC3 && i + 1 < text.size()) {
      const auto d = static_cast<unsigned char>(text[i + 1]);
      const char* spelt = nullptr;
      if (d == 0xA4 || d == 0x84) spelt = "ae";
      if (d == 0xB6 || d == 0x96) spelt = "oe";
      if (d == 0xBC || d == 0x9C) spelt = "ue";
      if (d == 0x9F) spelt = "ss";
      if (spelt) {
        out += spelt;
        ++i;
        continue;
      }
    }
    out += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  }
  return out;
}

}  // namespace

std::string roomTypeFromName(const std::string& name) {
  const std::string folded = fold(name);
  for (const Keyword& k : kKeywords)
    if (folded.find(k.word) != std::string::npos) return k.type;
  return {};
}

}  // namespace luxplan::io
