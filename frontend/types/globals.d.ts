// Globals of StarCal's static frontend, for `tsc --checkJs` (tsconfig.json); never served as code.

interface Window {
  /** plotly.js, a classic script (/vendor/plotly.min.js) on the review pages */
  Plotly: {
    newPlot(div: HTMLElement, data: object[], layout?: object, config?: object): Promise<HTMLElement>;
    react(div: HTMLElement, data: object[], layout?: object, config?: object): Promise<HTMLElement>;
    purge(div: HTMLElement): void;
    [name: string]: any;
  };
  /** the message table of frontend/i18n.js, for the browser tests */
  starcalI18n: Record<string, any>;
  /** the field app's state and outbox, for the browser tests */
  starcalField: Record<string, any>;
  /** a page's data requests started by review/early.js before its modules load, by path;
   *  js/api.js takes each once (its first GET of that path with the same token) */
  starcalEarly?: Map<string, { token: string; answer: Promise<Response> }>;
}
