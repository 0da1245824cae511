// LOCAL STUB (not simulator code): Acme.JPM.Encoders is not present in the uscbp/mns index.
// Only used by HV.createGif (canvas snapshot), never called during BABBLE.
package Acme.JPM.Encoders;
public class GifEncoder {
    public GifEncoder(java.awt.Image img, java.io.OutputStream out) { }
    public void encode() throws java.io.IOException { }
}
