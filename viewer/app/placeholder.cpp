// Placeholder so the viewer library has a source until viewer/app lands (issue 5).
namespace shadelab::app {
int kViewerPlaceholder = 0;
}
