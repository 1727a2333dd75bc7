#include "bindings.h"
#include "fap/fap_table.h"

namespace py = pybind11;

namespace fapmuscle::bind {

void bind_table(py::module_& m) {
  m.attr("NUM_FAPS") = kNumFaps;
  m.def(
      "fap_table",
      [] {
        py::list rows;
        static const char* kinds[] = {"high_level", "translation", "rotation", "scale"};
        for (const FapInfo& f : fap_table()) {
          py::dict d;
          d["number"] = f.number;
          d["name"] = f.name;
          d["unit"] = fapu_name(f.unit);
          d["bidirectional"] = f.bidirectional;
          d["fdp"] = f.fdp;
          d["kind"] = kinds[static_cast<int>(f.kind)];
          d["axis"] = f.axis;
          d["sign"] = f.sign;
          d["direction"] = f.direction;
          d["group"] = f.group;
          d["group_name"] = fap_group_name(f.group);
          d["mirror"] = f.mirror;
          d["counterpart"] = f.counterpart;
          d["range"] = py::make_tuple(f.range_min, f.range_max);
          rows.append(d);
        }
        return rows;
      },
      "The 68 FAPs as a list of dicts (index i is FAP i+1): number, name, unit, bidirectional,\n"
      "fdp, kind, axis (0 x, 1 y, 2 z in Blender axes), sign, direction, group, group_name,\n"
      "mirror, counterpart (inner/outer lip), range (min, max).");
  py::list visemes, expressions;
  for (int i = 0; i < kNumVisemes; ++i) visemes.append(viseme_name(i));
  for (int i = 0; i < kNumExpressions; ++i) expressions.append(expression_name(i));
  m.attr("VISEMES") = visemes;
  m.attr("EXPRESSIONS") = expressions;
}

}  // namespace fapmuscle::bind
