// SPDX-License-Identifier: MIT
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ifc/step.h"
#include "luxplan/core/error.h"

namespace luxplan::io::step {
namespace {

using ::testing::HasSubstr;

std::string wrap(const std::string& data, const std::string& schema = "IFC4") {
  return "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ViewDefinition [CoordinationView]'),'2;1');\n"
         "FILE_NAME('t.ifc','2024-01-01T00:00:00',(''),(''),'','','');\nFILE_SCHEMA(('" +
         schema + "'));\nENDSEC;\nDATA;\n" + data + "ENDSEC;\nEND-ISO-10303-21;\n";
}

// The error a parse throws (fails the test when none is thrown).
Error parseError(const std::string& text) {
  try {
    File::parse(text, "t.ifc");
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return Error("", "");
}

TEST(Step, ReadsSchemaAndEntities) {
  auto f = File::parse(
      wrap("#1=IFCCARTESIANPOINT((0.,1.5,-2.E-3));\n#2=IFCDIRECTION((1.,0.,0.));\n"), "t.ifc");
  EXPECT_EQ(f->schema(), Schema::Ifc4);
  EXPECT_EQ(f->size(), 2u);
  EXPECT_EQ(f->type(1), "IFCCARTESIANPOINT");
  EXPECT_EQ(f->line(2), 9);
  const auto xyz = Instance(*f, 1).numbers(0);
  ASSERT_EQ(xyz.size(), 3u);
  EXPECT_DOUBLE_EQ(xyz[1], 1.5);
  EXPECT_DOUBLE_EQ(xyz[2], -0.002);
  EXPECT_EQ(f->ofType("IFCDIRECTION").size(), 1u);
  EXPECT_EQ(File::parse(wrap("", "IFC2X3"), "t.ifc")->schema(), Schema::Ifc2x3);
}

TEST(Step, DecodesEveryStringEncoding) {
  EXPECT_EQ(decodeString("it''s"), "it's");
  EXPECT_EQ(decodeString("a\\\\b"), "a\\b");
  EXPECT_EQ(decodeString("K\\X\\FCche"),
            "K\xC3\xBC"
            "che");  // ü, ISO 8859-1 byte
  EXPECT_EQ(decodeString("K\\X2\\00FC\\X0\\che"),
            "K\xC3\xBC"
            "che");                                                         // ü, UTF-16
  EXPECT_EQ(decodeString("\\X2\\00DF20AC\\X0\\"), "\xC3\x9F\xE2\x82\xAC");  // ß€, two units
  EXPECT_EQ(decodeString("\\X2\\D83DDE00\\X0\\"), "\xF0\x9F\x98\x80");      // surrogate pair
  EXPECT_EQ(decodeString("\\X4\\0001F600\\X0\\"), "\xF0\x9F\x98\x80");      // the same, UCS-4
  EXPECT_EQ(decodeString("\\S\\|"), "\xC3\xBC");                            // '|' + 128 = ü
  EXPECT_EQ(decodeString("\\PA\\x"), "x");                                  // code page switch
  EXPECT_FALSE(decodeString("\\X\\G1"));
  EXPECT_FALSE(decodeString("\\X2\\00F\\X0\\"));
  EXPECT_FALSE(decodeString("\\Q"));

  auto f = File::parse(wrap("#1=IFCSPACE('K\\X2\\00FC\\X0\\che',$,'O''Brien');\n"), "t.ifc");
  const Instance space(*f, 1);
  EXPECT_EQ(space.string(0),
            "K\xC3\xBC"
            "che");
  EXPECT_EQ(space.string(1), "");
  EXPECT_EQ(space.string(2), "O'Brien");
}

TEST(Step, DecodesNestedListsTypedValuesEnumsAndUnset) {
  auto f = File::parse(wrap("#1=IFCX(((1,2),(3,(4.5))),IFCLABEL('x'),IFCLENGTHMEASURE(2.5),.T.,$,*,"
                            "#1,\"0FF\",());\n"),
                       "t.ifc");
  const Instance x(*f, 1);
  x.expect(9);
  const Value& nested = x.at(0);
  ASSERT_EQ(nested.kind, Value::Kind::List);
  ASSERT_EQ(nested.items.size(), 2u);
  EXPECT_EQ(nested.items[0].items[1].kind, Value::Kind::Integer);
  EXPECT_DOUBLE_EQ(nested.items[1].items[1].items[0].number, 4.5);
  EXPECT_EQ(x.at(1).kind, Value::Kind::Typed);
  EXPECT_EQ(x.at(1).text, "IFCLABEL");
  EXPECT_EQ(x.string(1), "x");
  EXPECT_DOUBLE_EQ(x.number(2), 2.5);
  EXPECT_EQ(x.enumeration(3), "T");
  EXPECT_EQ(x.at(4).kind, Value::Kind::Unset);
  EXPECT_EQ(x.at(5).kind, Value::Kind::Derived);
  EXPECT_TRUE(x.isUnset(4));
  EXPECT_TRUE(x.isUnset(5));
  EXPECT_EQ(x.ref(6).id(), 1u);
  EXPECT_EQ(x.at(7).kind, Value::Kind::Binary);
  EXPECT_TRUE(x.at(8).items.empty());
}

TEST(Step, ReadsCrlfCommentsAndLineNumbers) {
  std::string text =
      wrap("/* a comment\nover two lines */\n#5=IFCA(1.E-5,'a;b');\n#6=IFCB(\n#5);\n");
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  auto f = File::parse(crlf, "t.ifc");
  EXPECT_EQ(f->line(5), 10);
  EXPECT_EQ(f->line(6), 11);
  EXPECT_DOUBLE_EQ(Instance(*f, 5).number(0), 1e-5);
  EXPECT_EQ(Instance(*f, 5).string(1), "a;b");
  EXPECT_EQ(Instance(*f, 6).ref(0).type(), "IFCA");
}

TEST(Step, TruncatedFileNamesLineAndEntity) {
  const std::string full = wrap("#1=IFCA(1);\n#2=IFCB((1,2),'abc');\n");
  const Error e = parseError(full.substr(0, full.find("'abc'") + 2));
  EXPECT_EQ(e.line(), 9);
  EXPECT_THAT(e.what(), HasSubstr("t.ifc:9"));
  EXPECT_THAT(e.what(), HasSubstr("#2 IFCB"));
  EXPECT_THAT(e.what(), HasSubstr("truncated"));
  const Error end = parseError(full.substr(0, full.find("ENDSEC;\nEND")));
  EXPECT_THAT(end.what(), HasSubstr("truncated"));
}

TEST(Step, MissingSemicolonNamesTheEntity) {
  const Error e = parseError(wrap("#1=IFCA(1)\n#2=IFCB(2);\n"));
  EXPECT_EQ(e.line(), 8);
  EXPECT_THAT(e.what(), HasSubstr("#1 IFCA: expected ';'"));
  const Error open = parseError(wrap("#1=IFCA((1,2);\n"));
  EXPECT_THAT(open.what(), HasSubstr("#1 IFCA"));
}

TEST(Step, DanglingReferenceNamesTheReferrer) {
  const Error e = parseError(wrap("#1=IFCA(1);\n#2=IFCB(#1,(#1,#77));\n"));
  EXPECT_EQ(e.line(), 9);
  EXPECT_THAT(e.what(), HasSubstr("#2 IFCB"));
  EXPECT_THAT(e.what(), HasSubstr("#77"));
}

TEST(Step, WrongArgumentCountNamesTheEntity) {
  auto f = File::parse(wrap("#1=IFCA(1);\n#12=IFCEXTRUDEDAREASOLID(#1,#1,#1);\n"), "t.ifc");
  try {
    Instance(*f, 12).expect(4);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.line(), 9);
    EXPECT_THAT(e.what(), HasSubstr("#12 IFCEXTRUDEDAREASOLID: expected 4 arguments, found 3"));
  }
  EXPECT_THROW(Instance(*f, 12).number(0), Error);  // a reference is not a number
}

TEST(Step, UnknownSchemaIsAnError) {
  const Error e = parseError(wrap("", "AP214"));
  EXPECT_THAT(e.what(), HasSubstr("unsupported schema \"AP214\""));
  EXPECT_EQ(e.line(), 5);
  EXPECT_THAT(parseError("not a step file").what(), HasSubstr("ISO-10303-21"));
}

TEST(Step, MalformedArgumentsFailWhenDecoded) {
  auto f = File::parse(wrap("#1=IFCA(1,,2);\n#2=IFCA('\\X2\\00\\X0\\');\n"), "t.ifc");
  EXPECT_THROW(f->arguments(1), Error);
  try {
    f->arguments(2);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("#2 IFCA: malformed escape"));
  }
}

}  // namespace
}  // namespace luxplan::io::step
