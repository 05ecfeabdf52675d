# handeye::report — + formats, no OpenCV: the self-contained QA page and its
# SVG plots.
handeye_add_library(report EXPORT report SOURCES
  report_html.h report_html.cc
  report_html_answer.cc report_html_next_views.cc report_html_rig.cc
  internal/report_html_sections.h report_html_sections.cc
  internal/report_html_plots.h report_html_residual_plots.cc
  report_html_model_plots.cc report_html_view_plots.cc
  internal/report_html_util.h report_html_util.cc
  internal/report_svg.h report_svg.cc
  report_html_points.cc
  verify_html.h verify_html.cc
)
target_link_libraries(handeye_report PUBLIC handeye::formats
                      PRIVATE glog::glog)
