#include "fap/fdp_reader.h"

#include <cmath>

#include "fap/fap_decode.h"
#include "fap/fap_error.h"
#include "fap/fap_number.h"
#include "fap/xml_reader.h"

namespace fapmuscle {
namespace {

struct Ctx {
  const std::string& file;
  [[noreturn]] void fail(const XmlElement& e, const std::string& reason) const {
    throw FapFormatError(file, e.line, "<" + e.name + ">: " + reason);
  }
  double number(const XmlElement& e, const char* key, bool required = true,
                double fallback = 0) const {
    const std::string* v = e.attribute(key);
    if (!v) {
      if (required) fail(e, std::string("missing attribute ") + key);
      return fallback;
    }
    double out;
    if (!parse_number(v->data(), v->data() + v->size(), out))
      fail(e, std::string("attribute ") + key + "=\"" + *v + "\" is not a number");
    return out;
  }
  long long index(const XmlElement& e, const std::string& tok) const {
    double v;
    if (!parse_number(tok.data(), tok.data() + tok.size(), v) || v < 0 || v != std::floor(v) ||
        v > 9e15)
      fail(e, "vertex index '" + tok + "' is not a whole number >= 0");
    return static_cast<long long>(v);
  }
};

const XmlElement* only_child(const XmlElement& parent, const char* name) {
  auto c = parent.children_named(name);
  return c.empty() ? nullptr : c.front();
}

}  // namespace

FdpFile read_fdp_text(const std::string& text, const std::string& file) {
  Ctx ctx{file};
  auto root = parse_xml(text, file);
  if (root->name != "xfdp") ctx.fail(*root, "expected the root element <xfdp>");
  FdpFile out;
  const XmlElement* head = only_child(*root, "head");
  if (!head) ctx.fail(*root, "no <head> (it holds the FAPU)");
  if (const XmlElement* f = only_child(*head, "file"); f && f->attribute("version"))
    out.version = *f->attribute("version");
  const XmlElement* fapu = only_child(*head, "fapu");
  if (!fapu) ctx.fail(*head, "no <fapu>");
  for (const char* key : {"ENS0", "ES0", "IRISD0", "MNS0", "MW0"}) {
    double v = ctx.number(*fapu, key);
    if (!(v > 0)) ctx.fail(*fapu, std::string(key) + " must be > 0");
    out.fapu0[key] = v;
  }
  out.fapu.ENS = out.fapu0["ENS0"] / kFapuDivisor;
  out.fapu.ES = out.fapu0["ES0"] / kFapuDivisor;
  out.fapu.IRISD = out.fapu0["IRISD0"] / kFapuDivisor;
  out.fapu.MNS = out.fapu0["MNS0"] / kFapuDivisor;
  out.fapu.MW = out.fapu0["MW0"] / kFapuDivisor;
  out.fapu.AU = kAngleUnit;
  if (const XmlElement* t = only_child(*head, "translation"))
    out.translation = {ctx.number(*t, "x"), ctx.number(*t, "y"), ctx.number(*t, "z")};
  if (const XmlElement* r = only_child(*head, "rotation"))
    out.rotation = {ctx.number(*r, "axis_angle"), ctx.number(*r, "axis_x"),
                    ctx.number(*r, "axis_y"), ctx.number(*r, "axis_z")};

  std::map<std::string, int> per_mesh;
  for (const XmlElement* e : root->children_named("fdp")) {
    FdpPoint p;
    const std::string* name = e->attribute("name");
    if (!name || name->empty()) ctx.fail(*e, "missing attribute name");
    p.name = *name;
    if (const std::string* a = e->attribute("affects")) p.mesh = *a;
    const std::string* idx = e->attribute("index");
    if (!idx) ctx.fail(*e, "missing attribute index");
    p.index = ctx.index(*e, *idx);
    if (const XmlElement* ind = only_child(*e, "indices")) {
      const std::string& s = ind->text;
      size_t i = 0;
      while (i < s.size()) {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        size_t j = i;
        while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
        if (j > i) p.indices.push_back(ctx.index(*ind, s.substr(i, j - i)));
        i = j;
      }
    }
    for (const XmlElement* inf : e->children_named("influence")) {
      FdpInfluence fi;
      double fap = ctx.number(*inf, "fap");
      if (fap != std::floor(fap) || fap < 0 || fap >= kNumFaps)
        ctx.fail(*inf, "fap=\"" + *inf->attribute("fap") + "\" is not a FAP index 0..67");
      fi.fap = static_cast<int>(fap) + 1;
      if (const std::string* t = inf->attribute("type")) fi.type = *t;
      fi.weight = ctx.number(*inf, "weight", false, 0);
      p.influences.push_back(std::move(fi));
    }
    ++per_mesh[p.mesh];
    out.points.push_back(std::move(p));
  }
  int best = 0;
  for (const auto& [mesh, n] : per_mesh)
    if (n > best) best = n, out.skin_mesh = mesh;
  return out;
}

FdpFile read_fdp_file(const std::string& path) { return read_fdp_text(read_text_file(path), path); }

}  // namespace fapmuscle
