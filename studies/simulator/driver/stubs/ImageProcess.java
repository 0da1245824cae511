// LOCAL STUB (not simulator code): the original src/ImageProcess.java (an image-tracking GUI tool,
// 40,840 chars) was not transcribed; it is only referenced as an unused field type in Feature.java.
class ImageProcess { }
