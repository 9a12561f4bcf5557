// SPDX-License-Identifier: MIT
#include "colour_scale.h"

#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>

#include <algorithm>
#include <cmath>

namespace luxplan::gui {

void fillLookupTable(vtkLookupTable* table) {
  // Blue → cyan → green → yellow → red: the order lighting tools use for false colour.
  table->SetNumberOfTableValues(256);
  table->SetHueRange(0.667, 0.0);
  table->SetSaturationRange(0.85, 0.85);
  table->SetValueRange(0.95, 0.95);
  table->SetScaleToLog10();
  table->Build();
}

double niceScaleMaximum(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !(v > 0); }),
               values.end());
  if (values.empty()) return 0;
  const std::size_t k = static_cast<std::size_t>(0.98 * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  const double high = values[k];
  const double decade = std::pow(10.0, std::floor(std::log10(high)));
  for (double step : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (step * decade >= high * (1 - 1e-12)) return step * decade;
  return 10 * decade;
}

vtkSmartPointer<vtkDoubleArray> scaleLabels(double lowest, double highest) {
  auto labels = vtkSmartPointer<vtkDoubleArray>::New();
  labels->InsertNextValue(lowest);
  for (double decade = std::pow(10.0, std::floor(std::log10(lowest))); decade <= highest;
       decade *= 10)
    for (double step : {1.0, 2.0, 5.0}) {
      const double v = step * decade;
      if (v > lowest * 1.15 && v < highest / 1.15) labels->InsertNextValue(v);
    }
  labels->InsertNextValue(highest);
  return labels;
}

}  // namespace luxplan::gui
