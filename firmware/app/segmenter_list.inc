// The segmenters built into this pickline: PICKLINE_SEGMENTER(kind, factory, summary). One line
// per segmenter; the factory is defined in its own file under firmware/app/segmenters/ and makes
// the segmenter from the configuration at start-up (model files read and checked there).
// `truth` is not a segmenter: the frame loop hands the replay folder's labels straight through.
PICKLINE_SEGMENTER(SegmenterKind::kDnn, makeDnnSegmenterFor,
                   "OpenCV dnn ONNX model checked against its card (pipeline.model_path; docs/models.md)")
PICKLINE_SEGMENTER(SegmenterKind::kGmm, makeGmmSegmenterFor,
                   "GMM-Bayes colour classifier, fruit / background ([gmm] path; citrus paper)")
