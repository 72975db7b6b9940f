// Runs (deferred, in order) right after the uPlot script: when that asset did not load, every plot of the page
// would be an empty box, so say so at the top of the page instead, with the way to fix it.
(function () {
  if (window.uPlot) return;
  const banner = document.createElement("div");
  banner.className = "asset-error";
  banner.setAttribute("role", "alert");
  banner.textContent = "Plots are unavailable: the plotting library /static/vendor/uPlot.iife.min.js did not load. " +
    "It ships inside the telasto package; reinstall telasto, or in a checkout run `bash frontend/build.sh`.";
  const main = document.getElementById("main") || document.body;
  main.prepend(banner);
})();
