/**
 * \file curve_plot.cpp
 * \brief Stacked x/y charts written to PNG offscreen: one vtkChartXY per panel in a
 *        vtkChartMatrix (one column), lines (vtkPlotLine) or markers (vtkPlotPoints).
 */

#include <pcl_decoration/visualization/curve_plot.h>

#include "offscreen_png.h"

#include <pcl/console/print.h>

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartMatrix.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkVector.h>

namespace pcl_decoration
{
namespace visualization
{
namespace
{
/** \brief A two-column table (x, y) holding \a series, the y column named after it. */
vtkSmartPointer<vtkTable>
seriesTable(const CurveSeries& series)
{
  vtkNew<vtkDoubleArray> x, y;
  x->SetName("x");
  y->SetName(series.name.empty() ? "y" : series.name.c_str());
  x->SetNumberOfValues(static_cast<vtkIdType>(series.x.size()));
  y->SetNumberOfValues(static_cast<vtkIdType>(series.y.size()));
  for (std::size_t i = 0; i < series.x.size(); ++i)
  {
    x->SetValue(static_cast<vtkIdType>(i), series.x[i]);
    y->SetValue(static_cast<vtkIdType>(i), series.y[i]);
  }
  vtkSmartPointer<vtkTable> table = vtkSmartPointer<vtkTable>::New();
  table->AddColumn(x);
  table->AddColumn(y);
  return table;
}

/** \brief Fills \a chart with the title, axis labels and series of \a panel. */
void
drawPanel(vtkChart& chart, const PlotPanel& panel)
{
  chart.SetTitle(panel.title);
  chart.GetTitleProperties()->SetFontSize(14);
  chart.GetAxis(vtkAxis::BOTTOM)->SetTitle(panel.x_label);
  chart.GetAxis(vtkAxis::LEFT)->SetTitle(panel.y_label);
  bool named = false;
  for (const CurveSeries& series : panel.series)
  {
    vtkPlot* plot = chart.AddPlot(series.points ? vtkChart::POINTS : vtkChart::LINE);
    plot->SetInputData(seriesTable(series), 0, 1);
    plot->SetColor(series.colour[0], series.colour[1], series.colour[2], 255);
    plot->SetWidth(2.f);
    plot->SetLabel(series.name);
    if (auto* markers = vtkPlotPoints::SafeDownCast(plot); markers && series.points)
    {
      markers->SetMarkerStyle(vtkPlotPoints::CIRCLE);
      markers->SetMarkerSize(6.f);
    }
    named = named || !series.name.empty();
  }
  chart.SetShowLegend(named);
}

}  // namespace

bool
savePlot(const std::vector<PlotPanel>& panels, const std::string& png_path, int width, int height)
{
  bool anything = false;
  for (const PlotPanel& panel : panels)
    for (const CurveSeries& series : panel.series)
    {
      if (series.x.size() != series.y.size())
      {
        PCL_ERROR("[pcl_decoration::savePlot] series '%s' has %zu x values but %zu y values.\n", series.name.c_str(),
                  series.x.size(), series.y.size());
        return false;
      }
      anything = anything || !series.x.empty();
    }
  if (!anything)
  {
    PCL_ERROR("[pcl_decoration::savePlot] nothing to draw.\n");
    return false;
  }
  if (width < 1 || height < 1 || width > detail::kMaxImageSide || height > detail::kMaxImageSide)
  {
    PCL_ERROR("[pcl_decoration::savePlot] invalid size %d x %d.\n", width, height);
    return false;
  }
  if (!detail::displayAvailable("pcl_decoration::savePlot"))
    return false;
  if (!detail::writableLocation(png_path))
  {
    PCL_ERROR("[pcl_decoration::savePlot] cannot write %s.\n", png_path.c_str());
    return false;
  }

  vtkNew<vtkContextView> view;
  vtkRenderWindow* window = view->GetRenderWindow();
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(width, height);
  view->GetRenderer()->SetBackground(1., 1., 1.);

  vtkNew<vtkChartMatrix> matrix;
  view->GetScene()->AddItem(matrix);
  const int rows = static_cast<int>(panels.size());
  matrix->SetSize(vtkVector2i(1, rows));
  matrix->SetGutter(vtkVector2f(0.f, 60.f));  // room between panels for the x label and the next title
  matrix->SetBorders(60, 50, 30, 30);
  for (int i = 0; i < rows; ++i)
    drawPanel(*matrix->GetChart(vtkVector2i(0, rows - 1 - i)), panels[i]);  // row 0 is the bottom
  return detail::writeWindowPng(*window, png_path, "pcl_decoration::savePlot");
}
}  // namespace visualization
}  // namespace pcl_decoration
