// quadwind plot, internals shared by the library's files (figures.c,
// campaign_figs.c, report.c, viewer.c); not installed.
#ifndef QWP_PLOT_INTERNAL_H
#define QWP_PLOT_INTERNAL_H

#include <stddef.h>

// the gnuplot executable on the PATH into out; 0 if found
int qwp_find_gnuplot(char* out, size_t out_sz);

// run gnuplot on scripts[0..n-1] in folder dir (output to dir/gnuplot.log) and
// wait; 0, or -1 with a message (the end of gnuplot.log)
int qwp_run_gnuplot(const char* gnuplot, const char* dir, const char* const* scripts, int n,
                    char* err, size_t err_sz);

// the figures of a campaign folder into dir/figures/ (campaign_figs.c): each
// statistic against each swept parameter with its 95 % interval, and the
// histograms over the seeds. 0; QWP_PLOT_NO_GNUPLOT (scripts written) or -1
// with a message
int qwp_plot_campaign(const char* dir, char* err, size_t err_sz);

// the names (no .png) of the campaign figures that exist in dir/figures, at
// most max; returns how many
int qwp_campaign_figures(const char* dir, char (*names)[160], int max);

#endif
