// FAPU from feature points, the XML reader and Xface's .fdp.
#include <gtest/gtest.h>

#include <filesystem>

#include "fap/fap_error.h"
#include "fap/fapu.h"
#include "fap/fdp_reader.h"
#include "fap/xml_reader.h"
#include "fap_test_util.h"

namespace fapmuscle {
namespace {

std::map<std::string, std::array<double, 3>> face_points() {
  // Blender axes: +X the face's left, +Z up. Distances chosen to give round units.
  return {{"3.1", {30, 0, 10.24}},  {"3.3", {30, 0, 0}},      {"3.2", {-30, 0, 10.24}},
          {"3.4", {-30, 0, 0}},     {"3.5", {30, 0, 5}},      {"3.6", {-30, 0, 5}},
          {"9.15", {0, -5, -46.2}}, {"2.2", {0, -4, -76.92}}, {"8.3", {25.6, 0, -80}},
          {"8.4", {-25.6, 0, -80}}};
}

TEST(Fapu, UnitsAreDistanceOver1024) {
  FapuValues f = fapu_from_points(face_points());
  EXPECT_DOUBLE_EQ(f.IRISD, 10.24 / 1024);
  EXPECT_DOUBLE_EQ(f.ES, 60.0 / 1024);
  EXPECT_DOUBLE_EQ(f.ENS, 51.2 / 1024);
  EXPECT_NEAR(f.MNS, 30.72 / 1024, 1e-15);
  EXPECT_DOUBLE_EQ(f.MW, 51.2 / 1024);
  EXPECT_DOUBLE_EQ(f.AU, 1e-5);
}

TEST(Fapu, OneEyeIsEnoughForIrisd) {
  auto p = face_points();
  p.erase("3.2");
  p["3.1"][2] = 20.48;
  EXPECT_DOUBLE_EQ(fapu_from_points(p).IRISD, 20.48 / 1024);
}

TEST(Fapu, MissingOrCoincidentPointsAreNamed) {
  auto p = face_points();
  p.erase("8.4");
  try {
    fapu_from_points(p);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "FAPU MW needs feature point 8.4");
  }
  p = face_points();
  p["3.6"] = p["3.5"];
  EXPECT_THROW(fapu_from_points(p), std::invalid_argument);
}

TEST(XmlReader, ParsesElementsAttributesTextAndEntities) {
  auto root = parse_xml(
      "<?xml version=\"1.0\"?>\n<!-- c -->\n<a x='1' y=\"&lt;&amp;&#65;&#x42;\">t1<b/>"
      "<!-- inner --><![CDATA[<raw>]]>t2</a>\n",
      "t.xml");
  EXPECT_EQ(root->name, "a");
  EXPECT_EQ(*root->attribute("y"), "<&AB");
  EXPECT_EQ(root->text, "t1<raw>t2");
  ASSERT_EQ(root->children.size(), 1u);
  EXPECT_EQ(root->children[0]->name, "b");
  EXPECT_EQ(root->children[0]->line, 3);  // after the declaration and the comment
}

void expect_xml_error(const std::string& xml, const std::string& message) {
  try {
    parse_xml(xml, "f.fdp");
    ADD_FAILURE() << xml;
  } catch (const FapFormatError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(XmlReader, ErrorsNameTheLine) {
  expect_xml_error("<a>\n<b>\n</a>", "f.fdp:3: </a> closes <b> (line 2)");
  expect_xml_error("<a>\n<b x=1/></a>", "f.fdp:2: attribute x: expected a quote");
  expect_xml_error("<a>&bogus;</a>", "f.fdp:1: unknown entity &bogus;");
  expect_xml_error("<a>\n", "f.fdp:2: element <a> (line 1) is not closed");
  expect_xml_error("<a/><b/>", "f.fdp:1: content after the root element");
  expect_xml_error("<a x='1' x='2'/>", "f.fdp:1: duplicate attribute x in <a>");
  std::string deep;
  for (int i = 0; i < 300; ++i) deep += "<a>";
  EXPECT_THROW(parse_xml(deep, "f"), FapFormatError);
}

TEST(FdpReader, MinimalFile) {
  FdpFile f = read_fdp_text(
      "<xfdp><head><file version='0.2'/><fapu ENS0='51' ES0='69' IRISD0='16' MNS0='30' "
      "MW0='50'/></head>\n<fdp affects='m' index='7' name='2.1'><indices>1 2 3</indices>"
      "<influence fap='2' type='RaisedCosInfluenceSph' weight='0.3'/></fdp></xfdp>",
      "x.fdp");
  EXPECT_EQ(f.version, "0.2");
  EXPECT_DOUBLE_EQ(f.fapu.ES, 69.0 / 1024);
  ASSERT_EQ(f.points.size(), 1u);
  EXPECT_EQ(f.points[0].index, 7);
  EXPECT_EQ(f.points[0].indices, (std::vector<long long>{1, 2, 3}));
  EXPECT_EQ(f.points[0].influences[0].fap, 3);  // Xface's index 2 is FAP 3 (open_jaw)
  EXPECT_EQ(f.skin_mesh, "m");
}

TEST(FdpReader, BadFilesAreNamed) {
  try {
    read_fdp_text("<xfdp>\n<head><fapu ES0='69'/></head></xfdp>", "alice.fdp");
    ADD_FAILURE();
  } catch (const FapFormatError& e) {
    EXPECT_EQ(std::string(e.what()), "alice.fdp:2: <fapu>: missing attribute ENS0");
  }
  EXPECT_THROW(read_fdp_text("<xfdp><head><fapu ENS0='a' ES0='1' IRISD0='1' MNS0='1' MW0='1'/>"
                             "</head></xfdp>"),
               FapFormatError);
  EXPECT_THROW(read_fdp_text("<other/>"), FapFormatError);
  EXPECT_THROW(read_fdp_file("/nonexistent.fdp"), FapIoError);
}

TEST(FdpReader, XfaceAlice) {
  auto p = test::shared_path("data/fap/xface/alice.fdp");
  if (!std::filesystem::exists(p)) GTEST_SKIP() << p << " is absent";
  FdpFile f = read_fdp_file(p.string());
  EXPECT_EQ(f.fapu0.at("ENS0"), 51);
  EXPECT_EQ(f.fapu0.at("ES0"), 69);
  EXPECT_EQ(f.fapu0.at("IRISD0"), 16);
  EXPECT_EQ(f.fapu0.at("MNS0"), 30);
  EXPECT_EQ(f.fapu0.at("MW0"), 50);
  EXPECT_DOUBLE_EQ(f.fapu.MNS, 30.0 / 1024);
  EXPECT_EQ(f.skin_mesh, "alice.wrl_3");
  EXPECT_EQ(f.points.size(), 35u);
  EXPECT_EQ(f.points[0].name, "2.1");
  EXPECT_EQ(f.points[0].index, 2395);
  EXPECT_EQ(f.translation[2], -659);
}

}  // namespace
}  // namespace fapmuscle
