// The interactive viewer: a run's 3D replay and time series, and a campaign's
// statistics against its swept parameters. Static pages, every script and
// style inlined (uPlot, plot/vendor/), nothing fetched. See docs/figures.md.
#ifndef QWP_VIEWER_H
#define QWP_VIEWER_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

// the run page's file name, in the run folder
#define QWP_VIEWER_PAGE "viewer.html"

// at most this many samples per series are drawn (every k-th row of
// timeseries.csv, and the last); the data files are not changed
#define QWP_VIEWER_MAX_SAMPLES 3000

// Write run_dir/viewer.html from run_dir/timeseries.csv, summary.json (if any)
// and scenario.cfg (arm length and layout, if any). 0 on success, else -1
// with a message (file, line) in err.
int qwp_viewer_run_page(const char* run_dir, char* err, size_t err_sz);

// For the report: write base/prefix/viewer.html and print, to html, the
// replay embedded (an iframe) with a link to it, and to md a link; or, if
// the page cannot be written, a note saying why. prefix "" is base itself.
void qwp_viewer_run_section(FILE* html, FILE* md, const char* base, const char* prefix);

// 1 if dir is a campaign folder (aggregate.csv and campaign.json)
int qwp_viewer_is_campaign(const char* dir);

// Write dir/report.html for a campaign folder: each statistic's mean and 95 %
// interval (aggregate.csv) against each swept parameter (campaign.json).
// 0 on success, else -1 with a message in err.
int qwp_viewer_campaign_page(const char* dir, const char* version, char* err, size_t err_sz);

#ifdef __cplusplus
}
#endif
#endif
